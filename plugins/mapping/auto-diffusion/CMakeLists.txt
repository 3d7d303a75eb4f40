sfx_add_plugin(auto-diffusion SOURCES auto_diffusion.cpp LIBRARIES Eigen3::Eigen)
