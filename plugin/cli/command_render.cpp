// tstn render: meshes or sequence frames to a PNG, headless; a contact sheet of frames; an animated
// GIF of sequences side by side.
#include <algorithm>
#include <fstream>
#include <sstream>

#include "cli.h"
#include "command.h"
#include "input.h"
#include "tstn/evaluation/report/heat_map.h"
#include "tstn/evaluation/report/render.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/text_parse.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("inputs", po::value<std::vector<std::string>>()->multitoken()->required(),
       "meshes or sequences, drawn side by side")
      ("out,o", po::value<std::string>(), "PNG file to write")
      ("animate", po::value<std::string>(),
       "instead of --out: an animated GIF of every frame, the inputs side by side through one camera, with a frame "
       "counter (a mesh holds still; a shorter sequence holds its last frame)")
      ("fps", po::value<double>(), "--animate: frames per second (default: the first sequence's, else 30)")
      ("frame", po::value<int>()->default_value(0), "frame of each sequence to draw")
      ("frames", po::value<std::string>(),
       "a contact sheet: comma-separated frames, one row each, the inputs side by side in every row")
      ("values", po::value<std::string>(),
       "text file of one number per vertex, drawn as a heat map on every input (blue low, red high)")
      ("max-value", po::value<double>(), "heat-map value drawn red (default: the largest value)")
      ("unit", po::value<std::string>()->default_value("m"), "--values: their unit, written on the colour bar")
      ("labels", po::value<std::string>(), "comma-separated names drawn above the inputs, one an input (a contact sheet: above its top row)")
      ("yaw", po::value<double>()->default_value(0.0), "turn about +Y in degrees; 0 shows the front")
      ("pitch", po::value<double>()->default_value(0.0), "tilt in degrees")
      ("width", po::value<int>()->default_value(800), "image width in pixels")
      ("height", po::value<int>()->default_value(800), "image height in pixels (with --frames: each row's)");
  positional.add("inputs", -1);
}

Eigen::VectorXd read_values(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError("cannot open the values file", {path});
  std::vector<double> values;
  std::string line;
  long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::vector<std::string_view> tokens;
    geometry::internal::split_tokens(line, tokens);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    double v;
    if (!geometry::internal::parse_double(tokens[0], v) || !std::isfinite(v)) {
      throw InvalidInput("'" + std::string(tokens[0]) + "' is not a finite number", {path, lineno});
    }
    values.push_back(v);
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

constexpr double kMaxPixels = 64e6;
// An animation: 2000 megapixels drawn, about 3,000 frames of 800 x 800.
constexpr double kMaxAnimationPixels = 2000e6;

// --animate: every frame of the longest input through one camera, a counter in the corner, as a GIF.
int animate(const po::variables_map& vm, CommandContext& context, const std::vector<LoadedInput>& inputs,
            const eval::RenderOptions& options,
            const std::function<std::vector<eval::RenderItem>(int, bool)>& items_at) {
  int count = 1;
  double fps = 0.0;
  for (const LoadedInput& in : inputs) {
    if (!in.sequence) continue;
    count = std::max(count, static_cast<int>(in.sequence->sequence.num_frames()));
    if (fps <= 0) fps = in.sequence->sequence.fps;
  }
  if (vm.count("fps")) {
    fps = vm["fps"].as<double>();
    if (!(fps > 0) || !std::isfinite(fps)) throw po::invalid_option_value("--fps (a positive frame rate)");
  } else if (!(fps > 0) || !std::isfinite(fps)) {
    fps = 30.0;
  }
  // The rasteriser draws each frame twice at most (the palette's samples, then the frame): bound the work.
  const double pixels = static_cast<double>(options.width) * options.height * count;
  if (pixels > kMaxAnimationPixels) {
    throw po::invalid_option_value("--width and --height: " + std::to_string(count) + " frames of " +
                                   std::to_string(options.width) + "x" + std::to_string(options.height) + " make " +
                                   std::to_string(static_cast<long long>(pixels / 1e6)) +
                                   " megapixels, more than 2000; draw smaller frames");
  }
  const eval::FrameRenderer renderer([&items_at](int t) { return items_at(t, true); }, count, options);
  const int scale = std::max(1, options.height / 300);
  const std::string out = vm["animate"].as<std::string>();
  eval::write_gif(out, count, [&](int t) {
    eval::Image image = renderer.draw(t);
    eval::draw_text(image, 4 * scale, 4 * scale, "frame " + std::to_string(t + 1) + "/" + std::to_string(count),
                    Eigen::Vector3i(60, 60, 60), scale);
    return image;
  }, fps);
  context.out << "wrote " << out << " (" << count << " frames of " << options.width << "x" << options.height << " at "
              << fps << " fps, " << inputs.size() << " input" << (inputs.size() == 1 ? "" : "s") << ")\n";
  return kSuccess;
}

int run(const po::variables_map& vm, CommandContext& context) {
  if (vm.count("out") == vm.count("animate")) throw po::error("give --out FILE.png or --animate FILE.gif");
  if (vm.count("animate") && vm.count("frames")) throw po::error("--frames draws a contact sheet; --animate draws every frame");
  eval::RenderOptions options;
  if (vm.count("labels")) {
    std::istringstream list(vm["labels"].as<std::string>());
    for (std::string label; std::getline(list, label, ',');) options.labels.push_back(label);
    const std::size_t inputs = vm["inputs"].as<std::vector<std::string>>().size();
    if (options.labels.size() != inputs) {
      throw po::invalid_option_value("--labels: " + std::to_string(options.labels.size()) + " labels for " +
                                     std::to_string(inputs) + " inputs; give one an input");
    }
  }
  options.width = vm["width"].as<int>();
  options.height = vm["height"].as<int>();
  options.yaw_degrees = vm["yaw"].as<double>();
  options.pitch_degrees = vm["pitch"].as<double>();
  std::vector<int> frames = {vm["frame"].as<int>()};
  if (vm.count("frames")) {
    frames.clear();
    std::istringstream list(vm["frames"].as<std::string>());
    for (std::string f; std::getline(list, f, ',');) {
      std::size_t used = 0;
      int value = -1;
      try {
        value = std::stoi(f, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != f.size() || value < 0) {
        throw po::invalid_option_value("--frames " + f + " (write frame numbers, e.g. 0,50,100)");
      }
      frames.push_back(value);
    }
    if (frames.empty() || frames.size() > 64) throw po::invalid_option_value("--frames (1 to 64 frames)");
  }
  // The whole sheet, a row per frame and a column per input: 16 frames at 4096 x 4096 took 924 MB
  // and 43 s (issue 29, defect 17). 64 megapixels is a 8192 x 8192 image, about 220 MB.
  const double pixels = static_cast<double>(options.width) * options.height * static_cast<double>(frames.size()) *
                        static_cast<double>(vm["inputs"].as<std::vector<std::string>>().size());
  if (pixels > kMaxPixels) {
    throw po::invalid_option_value("--width, --height and --frames: the image would have " +
                                   std::to_string(static_cast<long long>(pixels / 1e6)) +
                                   " megapixels, more than 64; draw fewer or smaller frames");
  }

  std::vector<LoadedInput> inputs;
  for (const std::string& source : vm["inputs"].as<std::vector<std::string>>()) inputs.push_back(load_input(source, {}));
  Eigen::VectorXd values;
  eval::Colours colours;  // the heat map's, made once for every input and frame
  std::string values_path;
  if (vm.count("values")) {
    values_path = vm["values"].as<std::string>();
    values = read_values(values_path);
    eval::HeatScale scale;
    if (vm.count("max-value")) scale.max = vm["max-value"].as<double>();
    colours = eval::heat_colours(values, scale);
    // The bar shows the value drawn red: the given one, else the field's largest (heat_colours).
    options.colour_bar.max = scale.max > 0 ? scale.max : (values.size() > 0 ? values.maxCoeff() : 0.0);
    options.colour_bar.unit = vm["unit"].as<std::string>();
  }
  // The inputs at `frame`; with `hold`, a sequence shorter than it shows its last frame.
  auto items_at = [&](int frame, bool hold) {
    std::vector<eval::RenderItem> items;
    for (const LoadedInput& in : inputs) {
      eval::RenderItem item;
      if (in.mesh) {
        item.mesh = in.mesh->mesh;
      } else {
        const auto& seq = in.sequence->sequence;
        const int t = hold ? std::min(frame, static_cast<int>(seq.num_frames()) - 1) : frame;
        if (t < 0 || t >= seq.num_frames()) {
          throw InvalidInput("the sequence has " + std::to_string(seq.num_frames()) + " frames; frame " +
                             std::to_string(frame) + " is out of range", {in.source});
        }
        item.mesh = seq.frame(t);
      }
      if (!values_path.empty()) {
        if (values.size() != item.mesh.V.rows()) {
          throw InvalidInput("holds " + std::to_string(values.size()) + " values but the mesh has " +
                             std::to_string(item.mesh.V.rows()) + " vertices", {values_path});
        }
        item.colours = colours;
      }
      items.push_back(std::move(item));
    }
    return items;
  };
  if (vm.count("animate")) return animate(vm, context, inputs, options, items_at);
  std::vector<std::vector<eval::RenderItem>> rows;
  for (int frame : frames) rows.push_back(items_at(frame, false));
  const std::string out = vm["out"].as<std::string>();
  const eval::Image image = rows.size() == 1 ? eval::render(rows.front(), options) : eval::render_rows(rows, options);
  eval::write_png(out, image);
  context.out << "wrote " << out << " (" << image.width << "x" << image.height << ", ";
  if (rows.size() > 1) context.out << rows.size() << " rows of ";
  context.out << inputs.size() << " mesh" << (inputs.size() == 1 ? "" : "es") << ")\n";
  return kSuccess;
}

}  // namespace

Command render_command() {
  return {"render", "draw meshes or sequence frames to a PNG, or sequences to an animated GIF, headless", describe, run,
          "<mesh-or-sequence>... --out FILE.png [--frame N | --frames LIST] [--values FILE] | --animate FILE.gif"};
}

}  // namespace tstn::cli
