g2dp_library(diffusion DEPS g2dp_guidance g2dp_scenarios ${TORCH_LIBRARIES})
