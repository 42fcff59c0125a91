#include "occupancy/unet_model.h"

#include <atomic>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace g2dp {
namespace {

namespace F = torch::nn::functional;

std::atomic<bool> fused_tail_enabled{true};
std::atomic<bool> sparse_stem_enabled{true};

torch::nn::Conv2d Conv(int in, int out, int kernel, int stride = 1) {
  return torch::nn::Conv2d(
      torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2));
}

torch::Tensor ResizeTo(const torch::Tensor& x, const torch::Tensor& like) {
  return F::interpolate(x, F::InterpolateFuncOptions()
                               .size(std::vector<int64_t>{like.size(2), like.size(3)})
                               .mode(torch::kBilinear)
                               .align_corners(false));
}

}  // namespace

bool UNetOptions::IsValid(std::string* error) const {
  std::ostringstream why;
  if (base_channels < 1 || base_channels > 512) {
    why << "base_channels must be in [1, 512], got " << base_channels;
  } else if (levels < 0 || levels > 6) {
    why << "levels must be in [0, 6], got " << levels;
  } else if (!(prior > 0.0 && prior < 1.0)) {
    why << "prior must be in (0, 1), got " << prior;
  }
  if (why.str().empty()) return true;
  if (error) *error = why.str();
  return false;
}

UNetImpl::UNetImpl(int in_channels, int out_channels, const UNetOptions& options)
    : out_channels_(out_channels), cv_prior_(options.cv_prior) {
  if (cv_prior_ && in_channels <= out_channels) {
    throw std::invalid_argument("UNet: cv_prior needs the " + std::to_string(out_channels) +
                                " p_cv planes after the rasters, got " +
                                std::to_string(in_channels) + " input planes");
  }
  const int c = options.base_channels;
  stem_ = register_module("stem", Conv(in_channels, c, 3, 2));
  for (int l = 1; l <= options.levels; ++l) {
    encoders_.push_back(register_module("enc" + std::to_string(l), Conv(c << (l - 1), c << l, 3)));
  }
  for (int l = options.levels; l >= 1; --l) {
    decoders_.push_back(register_module("dec" + std::to_string(l),
                                        Conv((c << l) + (c << (l - 1)), c << (l - 1), 3)));
  }
  head_conv_ = register_module("head_conv", Conv(c, c, 3));
  head_out_ = register_module("head_out", Conv(c, out_channels, 1));
  if (options.input_skip) {
    skip_ = register_module("skip", Conv(in_channels, out_channels, 1));
    torch::NoGradGuard no_grad;
    skip_->weight.mul_(0.1);
    skip_->bias.zero_();
  }
  torch::NoGradGuard no_grad;
  if (cv_prior_) {
    // Zero correction: the untrained network reproduces the prior exactly.
    head_out_->weight.zero_();
    head_out_->bias.zero_();
    if (skip_) skip_->weight.zero_();
  } else {
    head_out_->bias.fill_(std::log(options.prior / (1.0 - options.prior)));
  }
}

torch::Tensor UNetImpl::HalfResolutionLogits(const torch::Tensor& x) {
  return HeadLogits(torch::relu(stem_->forward(x)));
}

torch::Tensor UNetImpl::HeadLogits(torch::Tensor h) {
  std::vector<torch::Tensor> skips;
  for (auto& enc : encoders_) {
    skips.push_back(h);
    h = torch::relu(enc->forward(F::max_pool2d(h, F::MaxPool2dFuncOptions(2).ceil_mode(true))));
  }
  for (auto& dec : decoders_) {
    const torch::Tensor skip = skips.back();
    skips.pop_back();
    h = torch::relu(dec->forward(torch::cat({ResizeTo(h, skip), skip}, 1)));
  }
  return head_out_->forward(torch::relu(head_conv_->forward(h)));
}

torch::Tensor UNetImpl::forward(const torch::Tensor& x) {
  return FullResolutionLogits(HalfResolutionLogits(x), x);
}

torch::Tensor UNetImpl::FullResolutionLogits(const torch::Tensor& head, const torch::Tensor& x) {
  torch::Tensor h = ResizeTo(head, x);
  if (skip_) h = h + skip_->forward(x);
  if (cv_prior_) {
    const torch::Tensor p_cv = x.narrow(1, x.size(1) - out_channels_, out_channels_);
    h = h + torch::logit(p_cv, kCvPriorEps);
  }
  return h;
}

void UNetImpl::SetFusedTail(bool enabled) { fused_tail_enabled = enabled; }
void UNetImpl::SetSparseStem(bool enabled) { sparse_stem_enabled = enabled; }

UNetImpl::ParameterStamp UNetImpl::StampOf(const torch::nn::Conv2d& conv) {
  return {conv->weight.data_ptr(), conv->weight._version() + conv->bias._version()};
}

UNetStem& UNetImpl::Stem() {
  const ParameterStamp now = StampOf(stem_);
  if (!sparse_stem_ || !(now == stem_stamp_)) {
    const torch::Tensor w = stem_->weight.detach().contiguous();
    const torch::Tensor b = stem_->bias.detach().contiguous();
    sparse_stem_ = std::make_unique<UNetStem>(
        static_cast<int>(w.size(0)), static_cast<int>(w.size(1)),
        std::vector<float>(w.data_ptr<float>(), w.data_ptr<float>() + w.numel()),
        std::vector<float>(b.data_ptr<float>(), b.data_ptr<float>() + b.numel()));
    stem_stamp_ = now;
  }
  return *sparse_stem_;
}

torch::Tensor UNetImpl::StemOfFrame(const torch::Tensor& x) {
  const int channels = static_cast<int>(stem_->weight.size(0));
  if (!sparse_stem_enabled || !UNetStem::Supported(channels)) {
    return torch::relu(stem_->forward(x));
  }
  const int h = static_cast<int>(x.size(2)), w = static_cast<int>(x.size(3));
  torch::Tensor out = torch::empty({1, channels, (h + 1) / 2, (w + 1) / 2}, torch::kFloat32);
  Stem().Run(x.data_ptr<float>(), h, w, out.data_ptr<float>());
  return out;
}

std::shared_ptr<UNetTail> UNetImpl::Tail() {
  const ParameterStamp now = skip_ ? StampOf(skip_) : ParameterStamp{nullptr, 0};
  if (!tail_ || !(now == tail_stamp_)) {
    std::vector<float> weight, bias;
    if (skip_) {
      const torch::Tensor w = skip_->weight.detach().reshape({out_channels_, -1}).contiguous();
      const torch::Tensor b = skip_->bias.detach().contiguous();
      weight.assign(w.data_ptr<float>(), w.data_ptr<float>() + w.numel());
      bias.assign(b.data_ptr<float>(), b.data_ptr<float>() + b.numel());
    }
    const int in_channels = static_cast<int>(stem_->weight.size(1));
    tail_ = std::make_shared<UNetTail>(out_channels_, in_channels, weight, bias,
                                       cv_prior_ ? in_channels - out_channels_ : -1,
                                       static_cast<float>(kCvPriorEps));
    tail_stamp_ = now;
  }
  return tail_;
}

void UNetImpl::Probabilities(const torch::Tensor& x, float* out) {
  torch::InferenceMode guard;
  auto copy_out = [out](const torch::Tensor& logits) {
    const torch::Tensor o = torch::sigmoid(logits).contiguous();
    std::memcpy(out, o.data_ptr<float>(), o.numel() * sizeof(float));
  };
  if (x.size(0) != 1) return copy_out(forward(x));
  const torch::Tensor input = x.contiguous();
  const torch::Tensor head = HeadLogits(StemOfFrame(input)).contiguous();
  if (!fused_tail_enabled || !UNetTail::Supported(static_cast<int>(x.size(1)))) {
    return copy_out(FullResolutionLogits(head, input));
  }
  Tail()->Run(head.data_ptr<float>(), static_cast<int>(head.size(2)),
              static_cast<int>(head.size(3)), input.data_ptr<float>(),
              static_cast<int>(input.size(2)), static_cast<int>(input.size(3)), out);
}

std::shared_ptr<const UNetTail> UNetImpl::HeadForRegions(const torch::Tensor& x,
                                                         torch::Tensor* head) {
  if (x.size(0) != 1 || !fused_tail_enabled || !UNetTail::Supported(static_cast<int>(x.size(1)))) {
    return nullptr;
  }
  torch::InferenceMode guard;
  *head = HeadLogits(StemOfFrame(x.contiguous())).contiguous();
  return Tail();
}

void RastersToInput(const BevRasters& rasters, float* out) {
  std::memcpy(out, rasters.dynamic_history.data(), rasters.dynamic_history.size() * sizeof(float));
  std::memcpy(out + rasters.dynamic_history.size(), rasters.static_map.data(),
              rasters.static_map.size() * sizeof(float));
}

}  // namespace g2dp
