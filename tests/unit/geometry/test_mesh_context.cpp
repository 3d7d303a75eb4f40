// LazyMeshContext::shared: one object per key and mesh, made once even under concurrent first
// calls, typed, and nothing kept when make() fails.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <sfx/error.hpp>
#include <sfx/geometry/mesh_context.hpp>

using sfx::LazyMeshContext;

// shared() never looks at the mesh (only box_face_centers() does), so an empty one will do.

TEST_CASE("mesh context: one object per key, made once", "[geometry][mesh_context]") {
  const sfx::TriangleMesh mesh;
  const LazyMeshContext context(mesh);
  int made = 0;
  auto make = [&](int value) {
    return [&made, value] {
      ++made;
      return std::make_shared<const int>(value);
    };
  };
  const auto a = context.shared<int>("a", make(1));
  const auto again = context.shared<int>("a", make(2));
  const auto b = context.shared<int>("b", make(3));
  CHECK(a.get() == again.get());
  CHECK(*again == 1);  // the first make() wins; the second is not called
  CHECK(*b == 3);
  CHECK(made == 2);
}

TEST_CASE("mesh context: concurrent first calls wait for a single make()", "[geometry][mesh_context]") {
  const sfx::TriangleMesh mesh;
  const LazyMeshContext context(mesh);
  std::atomic<int> made{0};
  std::vector<const std::string*> seen(8, nullptr);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t)
    threads.emplace_back([&, t] {
      seen[t] = context
                    .shared<std::string>("slow",
                                         [&] {
                                           ++made;
                                           std::this_thread::sleep_for(std::chrono::milliseconds(50));
                                           return std::make_shared<const std::string>("value");
                                         })
                    .get();
    });
  for (auto& th : threads) th.join();
  CHECK(made == 1);
  for (const std::string* p : seen) CHECK(p == seen[0]);
}

TEST_CASE("mesh context: a key asked for as another type is refused", "[geometry][mesh_context]") {
  const sfx::TriangleMesh mesh;
  const LazyMeshContext context(mesh);
  context.shared<int>("k", [] { return std::make_shared<const int>(1); });
  CHECK_THROWS_AS(context.shared<double>("k", [] { return std::make_shared<const double>(1.0); }), sfx::PluginError);
  CHECK_THROWS_WITH(context.shared<double>("k", [] { return std::make_shared<const double>(1.0); }),
                    Catch::Contains("'k'") && Catch::Contains("one key must name one type"));
  CHECK(*context.shared<int>("k", [] { return std::make_shared<const int>(2); }) == 1);
}

TEST_CASE("mesh context: a failing make() keeps nothing, so the next call retries", "[geometry][mesh_context]") {
  const sfx::TriangleMesh mesh;
  const LazyMeshContext context(mesh);
  CHECK_THROWS_WITH(context.shared<int>("k", []() -> std::shared_ptr<const int> { throw std::runtime_error("no"); }),
                    "no");
  CHECK_THROWS_AS(context.shared<int>("k", [] { return std::shared_ptr<const int>(); }), sfx::PluginError);
  CHECK(*context.shared<int>("k", [] { return std::make_shared<const int>(7); }) == 7);
}
