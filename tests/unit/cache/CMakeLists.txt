sfx_add_test(test_cache
  SOURCES test_cache_key.cpp test_descriptor_cache.cpp test_cache_schema.cpp test_cache_crash.cpp cache_test_util.cpp
  LIBRARIES SQLite::SQLite3)

# Skeletal-graph codec (sfx/cache/graph_codec.hpp). The helpers use zlib to forge containers and the
# built-in measuring plugins to compare φ.
add_library(sfx_graph_codec_test_util STATIC graph_codec_test_util.cpp)
target_link_libraries(sfx_graph_codec_test_util PUBLIC sfx_test_support sfx_builtin_plugins ZLIB::ZLIB)
sfx_add_test(test_graph_codec SOURCES test_graph_codec.cpp test_format_bytes.cpp allocation_probe.cpp
  LIBRARIES sfx_graph_codec_test_util)
sfx_add_test(test_graph_codec_dataset SOURCES test_graph_codec_dataset.cpp LIBRARIES sfx_graph_codec_test_util
  LABELS dataset)
