// tstn plot: training curves from tstn train's JSONL logs, one series per log, as a PNG.
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.h"
#include "command.h"
#include "tstn/evaluation/report/plot.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/internal/read_file.h"

namespace tstn::cli {
namespace {

void describe(po::options_description& options, po::positional_options_description& positional) {
  options.add_options()
      ("logs", po::value<std::vector<std::string>>()->multitoken()->required(),
       "training logs as [LABEL=]FILE.jsonl (tstn train writes MODEL.pt.jsonl)")
      ("metric", po::value<std::string>()->default_value("val_rmsd"),
       "the log field to draw: loss_rec, loss_int, loss_ext, loss_adv, loss_d, loss_g, val_rmsd, val_rec")
      ("out,o", po::value<std::string>()->required(), "PNG file to write")
      ("title", po::value<std::string>()->default_value(""), "title (default: the metric)")
      ("log-y", "logarithmic y axis")
      ("width", po::value<int>()->default_value(900), "image width in pixels")
      ("height", po::value<int>()->default_value(540), "image height in pixels");
  positional.add("logs", -1);
}

int run(const po::variables_map& vm, CommandContext& context) {
  // A size no plot can have is a bad argument (exit 2), before any log is read (issue 29, defect 29).
  const int width = vm["width"].as<int>(), height = vm["height"].as<int>();
  if (width < 200 || width > 4096 || height < 200 || height > 4096) {
    throw po::invalid_option_value("--width " + std::to_string(width) + " --height " + std::to_string(height) +
                                   " (each 200 to 4096 pixels)");
  }
  const std::string metric = vm["metric"].as<std::string>();
  std::vector<eval::Series> series;
  for (const std::string& item : vm["logs"].as<std::vector<std::string>>()) {
    const auto eq = item.find('=');
    const std::string path = eq == std::string::npos ? item : item.substr(eq + 1);
    eval::Series s;
    s.name = eq == std::string::npos ? std::filesystem::path(path).stem().stem().string() : item.substr(0, eq);
    // A regular file only (a FIFO hung, a folder gave "nothing to plot": issue 29, defects 10, 26).
    std::istringstream in(geometry::internal::read_file(path));
    std::string line;
    long lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      if (line.empty()) continue;
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(line);
      } catch (const nlohmann::json::exception& e) {
        throw InvalidInput(std::string("not a JSON line: ") + e.what(), {path, lineno});
      }
      if (!j.is_object() || !j.contains(metric) || !j[metric].is_number() || !j.contains("epoch") ||
          !j["epoch"].is_number()) {
        throw InvalidInput("the line has no number \"" + metric + "\" and \"epoch\"", {path, lineno},
                           "--metric takes a field of tstn train's log");
      }
      // An epoch of 1.7e308 made a NaN axis (issue 29, defect 21).
      if (const double e = j["epoch"].get<double>(); !std::isfinite(e) || std::abs(e) > 1e9) {
        throw InvalidInput("the line's epoch " + j["epoch"].dump() + " is out of range", {path, lineno},
                           "pass the .jsonl that tstn train wrote");
      }
      s.x.push_back(j["epoch"].get<double>());
      const double v = j[metric].get<double>();
      // -1: no validation. The RMSD in centimetres, the unit of the results tables.
      s.y.push_back(v < 0 && metric.rfind("val_", 0) == 0 ? std::nan("") : metric == "val_rmsd" ? 100.0 * v : v);
    }
    series.push_back(std::move(s));
  }
  eval::PlotOptions o;
  o.title = vm["title"].as<std::string>().empty() ? metric : vm["title"].as<std::string>();
  o.y_label = metric == "val_rmsd" ? "val_rmsd (cm)" : metric;
  o.log_y = vm.count("log-y") > 0;
  o.width = vm["width"].as<int>();
  o.height = vm["height"].as<int>();
  const std::string out = vm["out"].as<std::string>();
  eval::write_png(out, eval::plot_series(series, o));
  context.out << "wrote " << out << " (" << series.size() << " curves of " << metric << ")\n";
  return kSuccess;
}

}  // namespace

Command plot_command() {
  return {"plot", "draw training curves from tstn train's JSONL logs to a PNG", describe, run,
          "[LABEL=]LOG.jsonl... --out FILE.png [--metric val_rmsd --log-y]"};
}

}  // namespace tstn::cli
