#include "tstn/network/training/trainer.h"

#include "tstn/network/model/skinning_rig.h"

#include "tstn/network/training/process_group.h"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "tstn/geometry/core/atomic_file.h"
#include "tstn/geometry/core/error.h"
#include "tstn/geometry/core/random.h"
#include "tstn/geometry/mesh/edges.h"
#include "tstn/network/model/device.h"
#include "tstn/network/model/internal/checkpoint_archive.h"
#include "tstn/network/model/tensor_convert.h"

namespace tstn::network {
namespace {

std::uint64_t mix(std::uint64_t x) { return geometry::splitmix64(x); }

std::uint64_t key(std::uint64_t seed, std::int64_t step, std::uint64_t salt) {
  return mix(mix(mix(seed) ^ static_cast<std::uint64_t>(step)) ^ salt);
}

// Names the first architecture option that differs.
void require_same(const NetworkOptions& a, const NetworkOptions& b, const std::string& file) {
  auto differ = [&](const char* what, const std::string& x, const std::string& y) {
    throw ModelError("the checkpoint was trained with " + std::string(what) + " " + x + ", this run asks for " + y,
                     {file}, "use the same architecture options, or start a new run");
  };
  if (a.num_vertices != b.num_vertices) differ("a template of vertex count", std::to_string(a.num_vertices), std::to_string(b.num_vertices));
  if (a.window != b.window) differ("window", std::to_string(a.window), std::to_string(b.window));
  if (a.width != b.width) differ("width", std::to_string(a.width), std::to_string(b.width));
  if (a.temporal != b.temporal) differ("temporal", to_string(a.temporal), to_string(b.temporal));
  if (a.pose_pool != b.pose_pool) differ("pose_pool", to_string(a.pose_pool), to_string(b.pose_pool));
  if (a.global_codes != b.global_codes) differ("global_codes", std::to_string(a.global_codes), std::to_string(b.global_codes));
  if (a.decoder != b.decoder) differ("decoder", to_string(a.decoder), to_string(b.decoder));
  if (a.output != b.output) differ("output", to_string(a.output), to_string(b.output));
  if (a.num_joints != b.num_joints) differ("a rig of joint count", std::to_string(a.num_joints), std::to_string(b.num_joints));
  if (a.residual_bound != b.residual_bound || a.pose_estimate != b.pose_estimate) {
    differ("another residual bound or pose estimate", "", "different ones");
  }
  if (a.carry_source != b.carry_source) differ("carry_source", a.carry_source ? "on" : "off", b.carry_source ? "on" : "off");
  if (a.given_source_rest != b.given_source_rest) {
    differ("given_source_rest", a.given_source_rest ? "on" : "off", b.given_source_rest ? "on" : "off");
  }
  if (a.shape_components != b.shape_components) {
    differ("a shape basis of column count", std::to_string(a.shape_components), std::to_string(b.shape_components));
  }
  if (a.global_hidden != b.global_hidden || a.lstm_hidden != b.lstm_hidden || a.lstm_layers != b.lstm_layers ||
      a.pointwise_hidden != b.pointwise_hidden || a.pooled_discriminator != b.pooled_discriminator) {
    differ("other hidden sizes", "", "different ones");
  }
}

void set_rate(torch::optim::Adam& optimizer, double rate) {
  for (auto& group : optimizer.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(rate);
}

torch::Tensor stack(const std::vector<torch::Tensor>& v, const torch::Device& d) { return torch::stack(v).to(d); }

}  // namespace

std::string to_string(LrSchedule schedule) { return schedule == LrSchedule::kCosine ? "cosine" : "constant"; }

LrSchedule parse_schedule(const std::string& name) {
  if (name == "constant") return LrSchedule::kConstant;
  if (name == "cosine") return LrSchedule::kCosine;
  throw InvalidInput("unknown learning-rate schedule '" + name + "'", {}, "use constant or cosine");
}

double learning_rate_at(const TrainOptions& options, std::int64_t step) {
  const double base = options.learning_rate;
  if (step < options.warmup_steps) return base * static_cast<double>(step + 1) / static_cast<double>(options.warmup_steps);
  if (options.schedule == LrSchedule::kConstant) return base;
  const double total = static_cast<double>(options.epochs) * options.steps_per_epoch;
  const double span = std::max(1.0, total - options.warmup_steps - 1);
  const double progress = std::min(1.0, static_cast<double>(step - options.warmup_steps) / span);
  const double low = base * options.final_lr_fraction;
  return low + 0.5 * (base - low) * (1.0 + std::cos(M_PI * progress));
}

Trainer::Trainer(const NetworkOptions& network, const TrainOptions& options, std::shared_ptr<const ExampleSource> source)
    : network_(network), options_(options), source_(std::move(source)), device_(select_device(options.device)) {
  if (!source_) throw InvalidInput("the trainer needs examples");
  if (network_.num_vertices == 0) network_.num_vertices = static_cast<int>(source_->num_vertices());
  network_.validate();
  if (network_.num_vertices != source_->num_vertices()) {
    throw InvalidInput("the model is for " + std::to_string(network_.num_vertices) + " vertices, the data has " +
                       std::to_string(source_->num_vertices()));
  }
  if (network_.window != source_->window()) {
    throw InvalidInput("the model's window is " + std::to_string(network_.window) + " frames, the data's " +
                       std::to_string(source_->window()));
  }
  if (source_->size(geometry::Split::kTrain) == 0) throw InvalidInput("there are no training windows");
  if (options_.batch < 1 || options_.steps_per_epoch < 1 || options_.epochs < 0) {
    throw InvalidInput("batch and steps per epoch must be positive");
  }
  if (!(options_.learning_rate > 0) || options_.warmup_steps < 0 || !(options_.final_lr_fraction >= 0) ||
      options_.final_lr_fraction > 1 || !(options_.clip_norm >= 0) || !std::isfinite(options_.clip_norm)) {
    throw InvalidInput("the learning rate must be positive, the warm-up 0 or more, the final fraction in [0, 1] and the clip "
                       "norm a finite number 0 or more");
  }
  const LossWeights& w = options_.weights;
  for (double weight : {w.reconstruction, w.intrinsic, w.extrinsic, w.adversarial, w.velocity}) {
    if (!(weight >= 0) || !std::isfinite(weight)) throw InvalidInput("loss weights must be finite and 0 or more");
  }
  torch::manual_seed(options_.seed);
  generator_ = Generator(network_);
  discriminator_ = Discriminator(network_);
  generator_->to(device_);
  discriminator_->to(device_);
  const auto adam = torch::optim::AdamOptions(options_.learning_rate).betas({0.9, 0.999});
  g_optimizer_ = std::make_unique<torch::optim::Adam>(generator_->parameters(), adam);
  // D has its own optimiser over its own parameters (the reference's D never trains).
  d_optimizer_ = std::make_unique<torch::optim::Adam>(discriminator_->parameters(), adam);
  edges_ = to_tensor(geometry::edges(source_->faces()), device_);
}

Trainer::~Trainer() = default;

void Trainer::set_process_group(std::shared_ptr<ProcessGroup> group) {
  group_ = std::move(group);
  if (!group_) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> all = generator_->parameters();
  for (const auto& p : discriminator_->parameters()) all.push_back(p);
  group_->broadcast(all);
}

void Trainer::require_finite(const char* what, double value) const {
  if (!std::isfinite(value)) {
    throw InvalidInput(std::string(what) + " is " + std::to_string(value) + " at step " + std::to_string(step_ + 1), {},
                       "the data may hold NaN or infinite coordinates (DatasetReader::verify), or the learning rate is too high");
  }
}

namespace {

// A given_source_rest model's example must carry its source's rest, [N, 3].
const torch::Tensor& checked_rest(const Example& e, int64_t N) {
  if (!e.source_rest.defined() || e.source_rest.dim() != 2 || e.source_rest.size(0) != N || e.source_rest.size(1) != 3) {
    std::ostringstream got;
    if (e.source_rest.defined()) got << e.source_rest.sizes(); else got << "none";
    throw InvalidInput("a given_source_rest model trains on each example's source rest [" + std::to_string(N) +
                           ", 3], and this example source gave " + got.str(),
                       {}, "fill Example::source_rest in ExampleSource::get, or train without --given-rest");
  }
  return e.source_rest;
}

}  // namespace

std::array<torch::Tensor, 4> Trainer::next_batch() const {
  const std::size_t n = source_->size(geometry::Split::kTrain);
  std::vector<torch::Tensor> poses, identities, targets, rests;
  const std::uint64_t first = group_ ? static_cast<std::uint64_t>(group_->rank()) * static_cast<std::uint64_t>(options_.batch) : 0;
  for (int b = 0; b < options_.batch; ++b) {
    const Example e = source_->get(geometry::Split::kTrain, key(options_.seed, step_, first + static_cast<std::uint64_t>(b)) % n);
    poses.push_back(e.pose);
    identities.push_back(e.identity);
    targets.push_back(e.target);
    if (network_.given_source_rest) rests.push_back(checked_rest(e, network_.num_vertices));
  }
  std::array<torch::Tensor, 4> batch{stack(poses, device_), stack(identities, device_), stack(targets, device_),
                                     rests.empty() ? torch::Tensor() : stack(rests, device_)};
  for (const auto& t : batch) {
    if (t.defined() && !torch::isfinite(t).all().item<bool>()) {
      throw InvalidInput("the windows of training step " + std::to_string(step_ + 1) + " hold NaN or infinite coordinates",
                         {}, "the data is damaged: check it (DatasetReader::verify) or regenerate it");
    }
  }
  return batch;
}

void Trainer::discriminator_step(const torch::Tensor& target, const torch::Tensor& pred, StepLosses& out) {
  const int64_t B = pred.size(0), T = pred.size(1), N = pred.size(2);
  d_optimizer_->zero_grad();
  const auto loss = discriminator_loss(discriminator_->forward(target.reshape({B * T, N, 3})),
                                       discriminator_->forward(pred.detach().reshape({B * T, N, 3})));
  out.discriminator = loss.item<double>();
  require_finite("D's loss", out.discriminator);
  loss.backward();
  if (group_) group_->average_gradients(discriminator_->parameters());
  if (options_.clip_norm > 0) torch::nn::utils::clip_grad_norm_(discriminator_->parameters(), options_.clip_norm);
  d_optimizer_->step();
}

torch::Tensor Trainer::generator_loss(const torch::Tensor& pred, const torch::Tensor& target,
                                      const torch::Tensor& identity, StepLosses& out) {
  const int64_t B = pred.size(0), T = pred.size(1), N = pred.size(2);
  torch::Tensor total = torch::zeros({}, pred.options());
  const LossWeights& w = options_.weights;
  if (w.reconstruction > 0) {
    const auto l = reconstruction_loss(pred, target);
    out.reconstruction = l.item<double>();
    total = total + w.reconstruction * l;
  }
  if (w.velocity > 0) {
    const auto l = velocity_loss(pred, target);
    out.velocity = l.item<double>();
    total = total + w.velocity * l;
  }
  if (w.intrinsic > 0) {
    const auto l = intrinsic_loss(pred, identity, edges_);
    out.intrinsic = l.item<double>();
    total = total + w.intrinsic * l;
  }
  if (w.extrinsic > 0) {
    torch::Generator subset = at::detail::createCPUGenerator(key(options_.seed, step_, 0xE27u));
    const auto l = extrinsic_loss(pred, target, options_.extrinsic_budget, &subset);
    out.extrinsic = l.item<double>();
    total = total + w.extrinsic * l;
  }
  if (w.adversarial > 0) {
    const auto l = generator_adversarial_loss(discriminator_->forward(pred.reshape({B * T, N, 3})));
    out.adversarial = l.item<double>();
    total = total + w.adversarial * l;
  }
  return total;
}

StepLosses Trainer::step() {
  const auto [pose, identity, target, source_rest] = next_batch();
  StepLosses out;
  out.learning_rate = learning_rate_at(options_, step_);
  set_rate(*g_optimizer_, out.learning_rate);
  set_rate(*d_optimizer_, out.learning_rate);
  generator_->train();
  discriminator_->train();
  // One forward of G serves both updates: D's step sees it detached, G's losses see it with its
  // graph. G's parameters do not change between the two, so this is the paper's D step (which runs
  // G a second time without gradients) at one forward less: a quarter of a width-1024 step.
  g_optimizer_->zero_grad();
  const auto pred = generator_->forward(pose, identity, source_rest);
  if (options_.weights.adversarial > 0) discriminator_step(target, pred, out);
  const auto total = generator_loss(pred, target, identity, out);
  out.generator_total = total.item<double>();
  require_finite("G's loss", out.generator_total);  // before the step: the model stays as it was
  total.backward();
  if (group_) group_->average_gradients(generator_->parameters());
  if (options_.clip_norm > 0) out.gradient_norm = torch::nn::utils::clip_grad_norm_(generator_->parameters(), options_.clip_norm);
  g_optimizer_->step();
  if (group_) {
    const auto mean = group_->average({out.reconstruction, out.intrinsic, out.extrinsic, out.adversarial,
                                       out.discriminator, out.velocity, out.generator_total});
    out = {mean[0], mean[1], mean[2], mean[3], mean[4], mean[5], mean[6], out.learning_rate, out.gradient_norm};
  }
  ++step_;
  return out;
}

std::pair<double, double> Trainer::validate(int count) {
  const std::size_t n = source_->size(geometry::Split::kValidation);
  if (count <= 0 || n == 0) return {-1.0, -1.0};
  torch::NoGradGuard no_grad;
  generator_->eval();
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(count), n);
  double rmsd = 0, rec = 0;
  for (std::size_t i = 0; i < k; ++i) {
    const Example e = source_->get(geometry::Split::kValidation, i * n / k);
    const auto pred = generator_->forward(e.pose.unsqueeze(0).to(device_), e.identity.unsqueeze(0).to(device_),
                                          network_.given_source_rest
                                              ? checked_rest(e, network_.num_vertices).unsqueeze(0).to(device_)
                                              : torch::Tensor());
    const auto target = e.target.unsqueeze(0).to(device_);
    rec += reconstruction_loss(pred, target).item<double>();
    rmsd += (pred - target).pow(2).sum(-1).mean(-1).sqrt().mean().item<double>();
  }
  return {rmsd / static_cast<double>(k), rec / static_cast<double>(k)};
}

void Trainer::run(const std::function<void(int, const StepLosses&)>& on_step,
                  const std::function<void(const EpochReport&)>& on_epoch) {
  while (epoch_ < options_.epochs) {
    const auto start = std::chrono::steady_clock::now();
    EpochReport report;
    report.epoch = epoch_ + 1;
    for (int s = 0; s < options_.steps_per_epoch; ++s) {
      const StepLosses l = step();
      report.mean.reconstruction += l.reconstruction / options_.steps_per_epoch;
      report.mean.intrinsic += l.intrinsic / options_.steps_per_epoch;
      report.mean.extrinsic += l.extrinsic / options_.steps_per_epoch;
      report.mean.adversarial += l.adversarial / options_.steps_per_epoch;
      report.mean.discriminator += l.discriminator / options_.steps_per_epoch;
      report.mean.velocity += l.velocity / options_.steps_per_epoch;
      report.mean.generator_total += l.generator_total / options_.steps_per_epoch;
      report.mean.gradient_norm += l.gradient_norm / options_.steps_per_epoch;
      report.mean.learning_rate = l.learning_rate;  // the epoch's last
      if (on_step) on_step(s + 1, l);
    }
    std::tie(report.validation_rmsd, report.validation_rec) = validate(options_.validation_examples);
    ++epoch_;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (on_epoch) on_epoch(report);
  }
}

std::string Trainer::parameter_checksum() const {
  std::vector<torch::Tensor> all = generator_->parameters();
  for (const auto& p : discriminator_->parameters()) all.push_back(p);
  return internal::tensors_checksum(all);
}

std::string Trainer::training_checksum() const {
  internal::Fnv1a h;
  for (const auto& p : discriminator_->parameters()) h.add(p);
  for (const auto& b : discriminator_->buffers()) h.add(b);
  for (const auto* optimizer : {g_optimizer_.get(), d_optimizer_.get()}) {
    for (const auto& group : optimizer->param_groups()) {
      for (const auto& p : group.params()) {
        const auto it = optimizer->state().find(c10::guts::to_string(p.unsafeGetTensorImpl()));  // as Adam keys it
        if (it == optimizer->state().end()) {
          h.add(std::string("no state;"));
          continue;
        }
        const auto& state = static_cast<const torch::optim::AdamParamState&>(*it->second);
        h.add("step " + std::to_string(state.step()) + ";");
        h.add(state.exp_avg());
        h.add(state.exp_avg_sq());
        if (state.max_exp_avg_sq().defined()) h.add(state.max_exp_avg_sq());
      }
    }
  }
  return h.hex();
}

void Trainer::save(const std::filesystem::path& path) const {
  torch::serialize::OutputArchive archive;
  CheckpointInfo info;
  info.network = network_;
  info.step = step_;
  info.epoch = epoch_;
  info.seed = options_.seed;
  info.body = options_.body;
  info.decimate = options_.decimate;
  info.training_checksum = training_checksum();
  internal::write_checkpoint_header(archive, info, source_->faces(), generator_);
  torch::serialize::OutputArchive g, d, go, dopt;
  generator_->save(g);
  discriminator_->save(d);
  g_optimizer_->save(go);
  d_optimizer_->save(dopt);
  archive.write("generator", g);
  archive.write("discriminator", d);
  archive.write("g_optimizer", go);
  archive.write("d_optimizer", dopt);
  geometry::write_file_atomically(path, [&archive](std::ostream& out) { archive.save_to(out); });
}

void Trainer::resume(const std::filesystem::path& path) {
  const std::string file = path.string();
  auto archive = internal::open_checkpoint(path);
  const internal::CheckpointHeader header = internal::read_checkpoint_header(archive, file);
  const CheckpointInfo& info = header.info;
  require_same(info.network, network_, file);
  {
    torch::serialize::InputArchive probe;
    try {
      archive.read("g_optimizer", probe);
    } catch (const std::exception&) {
      throw ModelError("the file is an inference-only model, without the optimiser state a resume needs", {file},
                       "resume from the training checkpoint instead");
    }
  }
  torch::Tensor faces;
  try {
    torch::serialize::InputArchive g, d, go, dopt;
    archive.read("faces", faces);
    archive.read("generator", g);
    archive.read("discriminator", d);
    archive.read("g_optimizer", go);
    archive.read("d_optimizer", dopt);
    generator_->load(g);
    discriminator_->load(d);
    g_optimizer_->load(go);
    d_optimizer_->load(dopt);
  } catch (const std::exception&) {
    throw ModelError("the checkpoint's modules or optimiser state do not load", {file}, "it is damaged; train again");
  }
  internal::verify_model(header, faces, generator_, file);
  if (info.schema >= 2 && training_checksum() != info.training_checksum) {
    throw ModelError(info.training_checksum.empty()
                         ? "the checkpoint has optimiser state but no training checksum, which every training "
                           "checkpoint of schema 2 or later carries"
                         : "the checkpoint's discriminator or optimiser state do not match its training checksum",
                     {file}, "the file is damaged; restore it or train again");
  }
  if (network_.output == OutputKind::kSkinned) {
    try {
      generator_->rig().validate(network_.num_vertices);
    } catch (const InvalidInput& e) {
      throw ModelError("the checkpoint's rig is inconsistent: " + e.reason(), {file}, "it is damaged; train again");
    }
  }
  generator_->to(device_);
  discriminator_->to(device_);
  step_ = info.step;
  epoch_ = info.epoch;
}

}  // namespace tstn::network
