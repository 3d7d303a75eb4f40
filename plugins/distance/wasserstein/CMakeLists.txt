sfx_add_plugin(wasserstein SOURCES wasserstein.cpp)
