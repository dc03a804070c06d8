// A kinematic tree of named joints. Parents come before their children, so one pass in index order
// composes transforms from the root outwards.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tstn::geometry {

// P  #J by 3 joint positions (metres).
using JointPositions = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Skeleton {
  std::vector<std::string> names;  // unique joint names
  std::vector<int> parents;        // parents[j] < j, and -1 for the root (joint 0 only)

  int size() const { return static_cast<int>(names.size()); }
  // Index of the joint called `name`, or -1.
  int find(const std::string& name) const;
  // The children of joint j, in index order.
  std::vector<int> children(int j) const;
  // Throws tstn::InvalidInput when names repeat, sizes differ or a parent does not precede its
  // child. `what` names the skeleton's source in the message.
  void validate(const std::string& what) const;
};

}  // namespace tstn::geometry
