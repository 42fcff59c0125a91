# Result rows (CSV; experiment rows, gzip), suite tables, comparisons and bootstrap statistics.
g2dp_library(experiments_report DEPS g2dp_evaluation ZLIB::ZLIB)
