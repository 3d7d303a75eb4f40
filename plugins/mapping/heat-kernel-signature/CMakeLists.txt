sfx_add_plugin(heat-kernel-signature SOURCES heat_kernel_signature.cpp LIBRARIES Eigen3::Eigen)
