g2dp_library(refine DEPS g2dp_guidance g2dp_evaluation PkgConfig::IPOPT NLopt::nlopt)
