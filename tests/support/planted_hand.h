// A procedural-body pose whose left hand rests against the body: the shared fixture of the contact
// tests. From the T-pose the left shoulder turns the arm down until the hand first touches another
// part (about 85 degrees).
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "tstn/geometry/bodies/contacts.h"
#include "tstn/geometry/bodies/procedural_body.h"

namespace tstn::test {

struct PlantedHand {
  geometry::Pose pose;
  double degrees = 0.0;                          // of the shoulder
  std::vector<geometry::Contact> hand_contacts;  // the hand's contacts in that pose
};

inline geometry::Pose shoulder_down(const geometry::BodyModel& body, double degrees) {
  const geometry::Skeleton& s = body.skeleton();
  geometry::Pose pose = geometry::Pose::identity(s.size());
  pose.rotations[static_cast<std::size_t>(s.find("l_shoulder"))] =
      Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180.0, -Eigen::Vector3d::UnitZ()));
  return pose;
}

inline geometry::BodyParts body_parts(const geometry::BodyModel& body) {
  return geometry::BodyParts(body.part_labels(), body.skeleton().parents, body.faces());
}

inline PlantedHand plant_hand(const geometry::BodyModel& body, const Eigen::VectorXd& beta) {
  const geometry::BodyParts parts = body_parts(body);
  const int wrist = body.skeleton().find("l_wrist");
  for (double degrees = 60; degrees <= 110; degrees += 0.5) {
    PlantedHand out{shoulder_down(body, degrees), degrees, {}};
    for (const auto& c : geometry::find_contacts(body.posed_vertices(beta, out.pose), parts, 0.01)) {
      if (parts.labels()[static_cast<std::size_t>(c.a)] == wrist || parts.labels()[static_cast<std::size_t>(c.b)] == wrist) {
        out.hand_contacts.push_back(c);
      }
    }
    if (!out.hand_contacts.empty()) return out;
  }
  return {};
}

}  // namespace tstn::test
