# Bird's-eye renders of scenarios, cost volumes and guidance (OpenCV).
g2dp_library(experiments_viz DEPS g2dp_experiments_assembly g2dp_scenarios g2dp_occupancy
             opencv_core opencv_imgproc opencv_imgcodecs)
