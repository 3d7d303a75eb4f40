#include <iostream>

#include <sfx/version.hpp>

int main() {
  std::cout << "sfx " << SFX_VERSION_STRING << "\n";
  return 0;
}
