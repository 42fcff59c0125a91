#include "experiments/report/open_loop_report.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

// ADE_H (final = false) or FDE_H per frame, or empty when the model's plans are shorter than H.
std::vector<double> PerFrame(const OpenLoopModel& model, int horizon, bool final) {
  std::vector<double> values;
  for (const std::vector<double>& row : model.displacements) {
    if (static_cast<int>(row.size()) < horizon) return {};
    double sum = 0.0;
    for (int k = 0; k < horizon; ++k) sum += row[k];
    values.push_back(final ? row[horizon - 1] : sum / horizon);
  }
  return values;
}

std::string Header(const std::vector<double>& horizons_s, const std::string& first) {
  std::ostringstream out;
  out << "| " << first << " |";
  for (double h : horizons_s) out << " ADE " << h << " s | FDE " << h << " s |";
  out << "\n|---|";
  for (size_t i = 0; i < horizons_s.size(); ++i) out << "---:|---:|";
  return out.str() + "\n";
}

}  // namespace

int HorizonPoses(double horizon_s, double pose_dt) {
  const double poses = horizon_s / pose_dt;
  const long rounded = std::lround(poses);
  if (rounded < 1 || std::abs(poses - rounded) > 1e-6) {
    std::ostringstream out;
    out << "open-loop table: horizon " << horizon_s << " s is not a positive whole number of "
        << pose_dt << " s poses";
    throw std::invalid_argument(out.str());
  }
  return static_cast<int>(rounded);
}

std::string OpenLoopTable(const std::vector<OpenLoopModel>& models,
                          const std::vector<double>& horizons_s, double pose_dt,
                          const BootstrapOptions& bootstrap) {
  if (models.empty()) throw std::invalid_argument("open-loop table: no models");
  for (const OpenLoopModel& m : models) {
    if (m.displacements.size() != models[0].displacements.size() || m.displacements.empty()) {
      throw std::invalid_argument(
          "open-loop table: model '" + m.label + "' has " + std::to_string(m.displacements.size()) +
          " frames, '" + models[0].label + "' " + std::to_string(models[0].displacements.size()));
    }
  }
  std::vector<int> poses;
  for (double h : horizons_s) poses.push_back(HorizonPoses(h, pose_dt));
  std::ostringstream out;
  out << Header(horizons_s,
                "model (" + std::to_string(models[0].displacements.size()) + " frames)");
  for (const OpenLoopModel& m : models) {
    out << "| " << m.label << " |";
    for (int h : poses) {
      for (bool final : {false, true}) {
        const std::vector<double> v = PerFrame(m, h, final);
        out << " " << (v.empty() ? "-" : FormatInterval(BootstrapMean(v, bootstrap))) << " |";
      }
    }
    out << "\n";
  }
  if (models.size() < 2) return out.str();
  out << "\n" << Header(horizons_s, "minus " + models[0].label);
  for (size_t i = 1; i < models.size(); ++i) {
    out << "| " << models[i].label << " |";
    for (int h : poses) {
      for (bool final : {false, true}) {
        const std::vector<double> base = PerFrame(models[0], h, final);
        const std::vector<double> v = PerFrame(models[i], h, final);
        out << " "
            << (v.empty() || base.empty()
                    ? "-"
                    : FormatInterval(PairedBootstrapDelta(base, v, bootstrap), 1.0, true))
            << " |";
      }
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace g2dp
