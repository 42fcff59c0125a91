g2dp_library(scenarios DEPS g2dp_core ZLIB::ZLIB pugixml::pugixml)
