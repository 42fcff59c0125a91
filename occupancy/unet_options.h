// Options of the occupancy U-Net (the network is in unet_model.h; this header is torch-free).
#pragma once

#include <string>

namespace g2dp {

struct UNetOptions {
  int base_channels = 8;
  int levels = 2;
  bool input_skip = true;
  double prior = 0.01;
  // Learned correction of the constant-velocity prior (see unet_model.h). Absent in checkpoints
  // written before the option existed, which therefore read as false.
  bool cv_prior = false;

  template <typename V>
  void Visit(V& v) {
    v("base_channels", base_channels, "channels c of the first level");
    v("levels", levels, "pooling levels below the stride-2 stem");
    v("input_skip", input_skip, "full-resolution 1x1 skip from the input to the logits");
    v("prior", prior, "initial occupancy probability (sets the output bias; unused with cv_prior)");
    v("cv_prior", cv_prior,
      "input the constant_velocity slices and add logit(p_cv) to the logits (zero-initialised "
      "head: the untrained network reproduces constant_velocity)");
  }
  bool IsValid(std::string* error) const;
};

}  // namespace g2dp
