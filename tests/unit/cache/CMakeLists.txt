sfx_add_test(test_cache
  SOURCES test_cache_key.cpp test_descriptor_cache.cpp test_cache_crash.cpp cache_test_util.cpp
  LIBRARIES SQLite::SQLite3)
