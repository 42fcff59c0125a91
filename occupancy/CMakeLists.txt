g2dp_library(occupancy DEPS g2dp_core g2dp_scenarios opencv_core opencv_imgproc ${TORCH_LIBRARIES})
