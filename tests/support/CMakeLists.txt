# Analytic test shapes (sfx::testing), shared by every test through sfx_test_support.
target_sources(sfx_test_support PRIVATE shapes.cpp temp_dir.cpp)
