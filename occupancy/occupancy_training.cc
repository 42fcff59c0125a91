#include "occupancy/occupancy_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "core/config.h"
#include "core/rng.h"
#include "occupancy/log_input.h"
#include "occupancy/oracle_predictor.h"
#include "occupancy/unet_model.h"
#include "scenarios/scenario_io.h"

namespace g2dp {
namespace fs = std::filesystem;

bool OccupancyModelConfig::IsValid(std::string* error) const {
  if (!raster.IsValid(error) || !unet.IsValid(error)) return false;
  if (num_slices < 1 || !(slice_dt > 0.0)) {
    if (error) *error = "num_slices must be >= 1 and slice_dt > 0";
    return false;
  }
  return true;
}

bool OccupancyTrainOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (epochs < 1)
    why << "epochs must be >= 1, got " << epochs;
  else if (steps_per_epoch < 0)
    why << "steps_per_epoch must be >= 0, got " << steps_per_epoch;
  else if (batch_size < 1)
    why << "batch_size must be >= 1, got " << batch_size;
  else if (!(learning_rate > 0.0))
    why << "learning_rate must be > 0, got " << learning_rate;
  else if (!(focal_alpha >= 0.0 && focal_alpha <= 1.0))
    why << "focal_alpha must be in [0, 1]";
  else if (!(focal_gamma >= 0.0))
    why << "focal_gamma must be >= 0";
  else if (frame_stride < 1)
    why << "frame_stride must be >= 1, got " << frame_stride;
  else if (max_val_samples < 0 || max_scenarios < 0)
    why << "max_* must be >= 0";
  else if (log_every < 1)
    why << "log_every must be >= 1, got " << log_every;
  else if (threads < 1)
    why << "threads must be >= 1, got " << threads;
  else if (output.empty())
    why << "output must name a folder";
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

bool OccupancyTrainConfig::IsValid(std::string* error) const {
  return model.IsValid(error) && train.IsValid(error);
}

std::vector<int> EvaluationHorizons(int num_slices, double slice_dt) {
  std::vector<int> horizons;
  for (double t : {1.0, 2.0, 3.0}) {
    const int tau = static_cast<int>(std::lround(t / slice_dt));
    if (tau >= 1 && tau <= num_slices) horizons.push_back(tau);
  }
  if (horizons.empty()) horizons.push_back(num_slices);
  return horizons;
}

std::vector<OccupancySampleRef> EnumerateOccupancySamples(const std::vector<Scenario>& scenarios,
                                                          const OccupancyModelConfig& model,
                                                          int frame_stride) {
  std::vector<OccupancySampleRef> refs;
  for (size_t s = 0; s < scenarios.size(); ++s) {
    const Scenario& scn = scenarios[s];
    const int horizon = static_cast<int>(std::lround(model.num_slices * model.slice_dt / scn.dt));
    for (int f = scn.start_frame(); f + horizon <= scn.last_frame(); f += frame_stride) {
      refs.push_back({static_cast<int>(s), f});
    }
  }
  return refs;
}

ConstantVelocityOptions CvPriorOptions(const OccupancyModelConfig& model) {
  ConstantVelocityOptions cv;
  cv.grid.grid = model.raster.grid;
  cv.grid.num_slices = model.num_slices;
  cv.grid.slice_dt = model.slice_dt;
  return cv;
}

OccupancySampleBuilder::OccupancySampleBuilder(const OccupancyModelConfig& model)
    : model_(model), rasterizer_(model.raster) {
  if (model.unet.cv_prior) cv_ = std::make_unique<ConstantVelocityPredictor>(CvPriorOptions(model));
}

int OccupancySampleBuilder::input_planes() const {
  return UNetInputChannels(model_.raster, model_.unet, model_.num_slices);
}

void OccupancySampleBuilder::Build(const Scenario& scenario, int frame, float* input,
                                   float* label) {
  const int history = (model_.raster.history_frames - 1) * model_.raster.history_stride + 1;
  const PlannerInput planner_input = LogPlannerInput(scenario, frame, history);
  rasterizer_.Rasterize(planner_input, &rasters_);
  RastersToInput(rasters_, input);
  const GridSpec& g = model_.raster.grid;
  if (cv_) {
    cv_->PredictInto(planner_input,
                     input + static_cast<size_t>(UNetInputChannels(model_.raster)) * g.cells());
  }
  std::fill(label, label + static_cast<size_t>(model_.num_slices) * g.cells(), 0.0f);
  for (int tau = 1; tau <= model_.num_slices; ++tau) {
    const int f = frame + static_cast<int>(std::lround(tau * model_.slice_dt / scenario.dt));
    RasterizeAgentsAtFrame(scenario, f, planner_input.ego.pose, g, true,
                           label + static_cast<size_t>(tau - 1) * g.cells());
  }
}

std::vector<Scenario> LoadSuite(const std::string& suite, int max_scenarios) {
  std::vector<std::string> files = ListSuiteFiles(suite);
  if (max_scenarios > 0 && static_cast<int>(files.size()) > max_scenarios)
    files.resize(max_scenarios);
  std::vector<Scenario> scenarios;
  scenarios.reserve(files.size());
  for (const std::string& file : files) scenarios.push_back(ReadScenario(file));
  return scenarios;
}

namespace {

torch::Tensor FocalLoss(const torch::Tensor& logits, const torch::Tensor& target, double alpha,
                        double gamma) {
  namespace F = torch::nn::functional;
  const torch::Tensor ce = F::binary_cross_entropy_with_logits(
      logits, target, F::BinaryCrossEntropyWithLogitsFuncOptions().reduction(torch::kNone));
  const torch::Tensor p = torch::sigmoid(logits);
  const torch::Tensor p_t = p * target + (1 - p) * (1 - target);
  const torch::Tensor alpha_t = alpha * target + (1 - alpha) * (1 - target);
  const torch::Tensor loss = alpha_t * torch::pow(1 - p_t, gamma) * ce;
  return loss.sum() / torch::clamp_min(target.sum(), 1.0);
}

// Batch buffers filled sample by sample, viewed as tensors without copies.
struct Batch {
  std::vector<float> input, label;
  int count = 0;
};

void FillBatch(OccupancySampleBuilder& builder, const std::vector<Scenario>& scenarios,
               const std::vector<OccupancySampleRef>& refs, size_t first, int size, int num_slices,
               Batch* batch) {
  const size_t in = static_cast<size_t>(builder.input_planes()) * builder.cells();
  const size_t out = static_cast<size_t>(num_slices) * builder.cells();
  batch->count = size;
  batch->input.resize(in * size);
  batch->label.resize(out * size);
  for (int b = 0; b < size; ++b) {
    const OccupancySampleRef& r = refs[(first + b) % refs.size()];
    builder.Build(scenarios[r.scenario], r.frame, batch->input.data() + b * in,
                  batch->label.data() + b * out);
  }
}

std::pair<torch::Tensor, torch::Tensor> AsTensors(Batch& batch, int planes, int slices,
                                                  const GridSpec& g) {
  return {torch::from_blob(batch.input.data(), {batch.count, planes, g.size_y, g.size_x}),
          torch::from_blob(batch.label.data(), {batch.count, slices, g.size_y, g.size_x})};
}

struct Validation {
  double loss = 0.0;
  std::vector<HorizonMetrics> metrics;
};

Validation Validate(UNet& net, OccupancySampleBuilder& builder, const std::vector<Scenario>& val,
                    const std::vector<OccupancySampleRef>& refs,
                    const OccupancyTrainConfig& config) {
  const OccupancyModelConfig& m = config.model;
  OccupancyMetrics metrics(EvaluationHorizons(m.num_slices, m.slice_dt), m.slice_dt);
  Validation result;
  if (refs.empty()) return result;
  net->eval();
  torch::NoGradGuard no_grad;
  Batch batch;
  double loss_sum = 0.0;
  int batches = 0;
  const int bs = config.train.batch_size;
  for (size_t first = 0; first < refs.size(); first += bs) {
    const int size = static_cast<int>(std::min<size_t>(bs, refs.size() - first));
    FillBatch(builder, val, refs, first, size, m.num_slices, &batch);
    auto [x, y] = AsTensors(batch, builder.input_planes(), m.num_slices, m.raster.grid);
    const torch::Tensor logits = net->forward(x);
    loss_sum +=
        FocalLoss(logits, y, config.train.focal_alpha, config.train.focal_gamma).item<double>();
    ++batches;
    const torch::Tensor p = torch::sigmoid(logits).contiguous();
    const size_t out = static_cast<size_t>(m.num_slices) * builder.cells();
    for (int b = 0; b < size; ++b) {
      metrics.Add(p.data_ptr<float>() + b * out, batch.label.data() + b * out, m.num_slices,
                  builder.cells());
    }
  }
  net->train();
  result.loss = loss_sum / batches;
  result.metrics = metrics.Compute();
  return result;
}

nlohmann::json MetricsJson(const Validation& v) {
  nlohmann::json j;
  j["val_loss"] = v.loss;
  for (const HorizonMetrics& h : v.metrics) {
    j["horizons"].push_back({{"tau", h.tau},
                             {"time_s", h.time},
                             {"iou", h.iou},
                             {"average_precision", h.average_precision},
                             {"brier", h.brier}});
  }
  return j;
}

// Writes via a temporary file and a rename so that an interrupted run keeps the last checkpoint.
template <typename Save>
void AtomicWrite(const fs::path& path, Save save) {
  const fs::path tmp = path.string() + ".tmp";
  save(tmp.string());
  fs::rename(tmp, path);
}

void WriteText(const fs::path& path, const std::string& text) {
  AtomicWrite(path, [&](const std::string& p) {
    std::ofstream out(p);
    out << text;
    if (!out) throw std::runtime_error("cannot write '" + p + "'");
  });
}

std::string FormatSeconds(double s) {
  std::ostringstream out;
  const int total = static_cast<int>(s);
  out << total / 3600 << "h" << std::setw(2) << std::setfill('0') << (total / 60) % 60 << "m"
      << std::setw(2) << total % 60 << "s";
  return out.str();
}

}  // namespace

OccupancyTrainResult TrainOccupancyUNet(const OccupancyTrainConfig& config,
                                        const std::vector<Scenario>& train,
                                        const std::vector<Scenario>& val, std::ostream& progress) {
  std::string error;
  if (!config.IsValid(&error)) throw std::invalid_argument("occupancy training config: " + error);
  const OccupancyModelConfig& m = config.model;
  const OccupancyTrainOptions& t = config.train;
  torch::set_num_threads(t.threads);
  torch::manual_seed(t.seed);

  const std::vector<OccupancySampleRef> samples =
      EnumerateOccupancySamples(train, m, t.frame_stride);
  if (samples.empty())
    throw std::runtime_error("occupancy training: no samples with a full horizon");
  std::vector<OccupancySampleRef> val_samples = EnumerateOccupancySamples(val, m, t.frame_stride);
  if (static_cast<int>(val_samples.size()) > t.max_val_samples) {
    std::vector<OccupancySampleRef> kept;
    for (int k = 0; k < t.max_val_samples; ++k) {
      kept.push_back(val_samples[k * val_samples.size() / t.max_val_samples]);
    }
    val_samples = kept;
  }

  const fs::path dir(t.output);
  fs::create_directories(dir);
  const std::string model_yaml = YAML::Dump(WriteOptions(m));
  UNet net(UNetInputChannels(m.raster, m.unet, m.num_slices), m.num_slices, m.unet);
  torch::optim::Adam optimizer(
      net->parameters(), torch::optim::AdamOptions(t.learning_rate).weight_decay(t.weight_decay));

  OccupancyTrainResult result;
  std::int64_t step = 0;
  const fs::path state_path = dir / "state.json";
  if (fs::exists(state_path)) {
    const auto previous =
        ReadOptions<OccupancyTrainConfig>(ConfigNode::FromFile((dir / "config.yaml").string()));
    if (YAML::Dump(WriteOptions(previous.model)) != model_yaml) {
      throw std::runtime_error("occupancy training: '" + dir.string() +
                               "' holds a checkpoint of a different model; choose another output");
    }
    std::ifstream in(state_path);
    const nlohmann::json state = nlohmann::json::parse(in);
    result.epochs_done = state.at("epochs_done").get<int>();
    step = state.at("step").get<std::int64_t>();
    torch::load(net, (dir / "model.pt").string());
    torch::load(optimizer, (dir / "optimizer.pt").string());
    result.resumed = true;
    progress << "resuming from " << dir.string() << " after epoch " << result.epochs_done
             << " (step " << step << ")\n";
  }
  {
    YAML::Node full = WriteOptions(config);
    WriteText(dir / "config.yaml", YAML::Dump(full) + "\n");
  }
  std::ofstream curve(dir / "loss_curve.csv", result.resumed ? std::ios::app : std::ios::trunc);
  if (!result.resumed) curve << "epoch,step,split,loss,seconds\n";

  OccupancySampleBuilder builder(m);
  const int steps_per_epoch =
      t.steps_per_epoch > 0 ? t.steps_per_epoch
                            : static_cast<int>((samples.size() + t.batch_size - 1) / t.batch_size);
  const std::int64_t total_steps =
      static_cast<std::int64_t>(t.epochs - result.epochs_done) * steps_per_epoch;
  progress << "training occupancy U-Net: " << samples.size() << " samples, " << val_samples.size()
           << " validation samples, " << steps_per_epoch << " steps/epoch, epochs "
           << result.epochs_done + 1 << ".." << t.epochs << "\n";
  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::int64_t run_steps = 0;
  bool first_window = true;
  Batch batch;
  net->train();
  for (int epoch = result.epochs_done; epoch < t.epochs; ++epoch) {
    std::vector<OccupancySampleRef> order = samples;
    Rng rng(DeriveSeed(t.seed, "occupancy_train", epoch));
    std::shuffle(order.begin(), order.end(), rng);
    double window = 0.0;
    int window_steps = 0;
    for (int s = 0; s < steps_per_epoch; ++s) {
      FillBatch(builder, train, order, static_cast<size_t>(s) * t.batch_size, t.batch_size,
                m.num_slices, &batch);
      auto [x, y] = AsTensors(batch, builder.input_planes(), m.num_slices, m.raster.grid);
      optimizer.zero_grad();
      const torch::Tensor loss = FocalLoss(net->forward(x), y, t.focal_alpha, t.focal_gamma);
      loss.backward();
      optimizer.step();
      ++step;
      ++run_steps;
      window += loss.item<double>();
      ++window_steps;
      if (window_steps == t.log_every || s + 1 == steps_per_epoch) {
        const double mean = window / window_steps;
        if (first_window) result.first_train_loss = mean;
        first_window = false;
        result.last_train_loss = mean;
        const double elapsed = seconds();
        const double eta = elapsed / run_steps * (total_steps - run_steps);
        curve << epoch + 1 << "," << step << ",train," << mean << "," << elapsed << "\n"
              << std::flush;
        progress << "epoch " << epoch + 1 << "/" << t.epochs << " step " << s + 1 << "/"
                 << steps_per_epoch << " loss " << mean << " (" << std::fixed
                 << std::setprecision(2) << run_steps / elapsed << " steps/s, elapsed "
                 << FormatSeconds(elapsed) << ", ETA " << FormatSeconds(eta) << ")"
                 << std::defaultfloat << std::setprecision(6) << "\n"
                 << std::flush;
        window = 0.0;
        window_steps = 0;
      }
    }
    const Validation v = Validate(net, builder, val, val_samples, config);
    result.last_val_loss = v.loss;
    result.last_val_metrics = v.metrics;
    curve << epoch + 1 << "," << step << ",val," << v.loss << "," << seconds() << "\n"
          << std::flush;
    progress << "epoch " << epoch + 1 << " validation loss " << v.loss;
    for (const HorizonMetrics& h : v.metrics) {
      progress << " | " << h.time << " s: IoU " << h.iou << " AP " << h.average_precision
               << " Brier " << h.brier;
    }
    progress << "\n" << std::flush;
    AtomicWrite(dir / "model.pt", [&](const std::string& p) { torch::save(net, p); });
    AtomicWrite(dir / "optimizer.pt", [&](const std::string& p) { torch::save(optimizer, p); });
    result.epochs_done = epoch + 1;
    WriteText(dir / "metrics.json", MetricsJson(v).dump(2) + "\n");
    WriteText(state_path,
              nlohmann::json{{"epochs_done", result.epochs_done}, {"step", step}}.dump(2) + "\n");
  }
  result.steps = step;
  return result;
}

}  // namespace g2dp
