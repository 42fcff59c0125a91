g2dp_library(evaluation DEPS g2dp_core ZLIB::ZLIB)
