#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

#include "fedem/core/error.hpp"
#include "fedem/de/material.hpp"
#include "fedem/io/sample_file.hpp"
#include "fedem/io/sample_hdf5.hpp"

using fedem::Vec3;
using namespace fedem;
namespace fs = std::filesystem;

namespace {

/// A fresh directory per test, removed afterwards.
class SampleIo : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / (std::string("fedem_sample_io_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    add_materials();
  }
  void TearDown() override { fs::remove_all(dir_); }
  [[nodiscard]] std::string file(const std::string& name) const { return (dir_ / name).string(); }

  void add_materials() {
    de::Material a;
    a.name = "sand";
    a.density = 2640.0;
    de::Material b;
    b.name = "heavy";
    b.density = 7800.0;
    mats_.add(a);
    mats_.add(b);
  }

  /// Particles with every field set to something non-trivial (irrational-looking doubles).
  [[nodiscard]] de::ParticleSet random_particles(int n) const {
    std::mt19937_64 rng(17);
    auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };  // [0, 1)
    de::ParticleSet p;
    for (int i = 0; i < n; ++i) {
      const int m = i % 2;
      p.add(Vec3(u(), u(), u()), 1e-3 + 1e-3 * u(), m, mats_);
      p.velocity.back() = Vec3(u() - 0.5, u() - 0.5, u() - 0.5);
      p.angular_velocity.back() = Vec3(10 * u(), -10 * u(), u());
      p.id.back() = 1000 + 7 * (n - i);  // not the index
      p.flags.back() = i % 5 == 0 ? de::kFixed : de::kFree;
    }
    return p;
  }

  fs::path dir_;
  de::MaterialTable mats_;
};

}  // namespace

TEST_F(SampleIo, Hdf5RoundTripIsExact) {
  const de::ParticleSet p = random_particles(257);
  io::SampleMetadata meta;
  meta.box = de::Box(Vec3(-0.1, 0.0, 0.2), Vec3(0.58, 0.3, 0.82));
  meta.description = "round trip";
  meta.values = {{"porosity", 0.39}, {"seed", 42.0}};
  const std::string path = file("sample.h5");
  io::write_sample_hdf5(path, p, meta);
  EXPECT_FALSE(fs::exists(path + ".partial"));

  io::SampleMetadata back_meta;
  const de::ParticleSet q = io::read_sample_hdf5(path, mats_, &back_meta);
  ASSERT_EQ(q.size(), p.size());
  for (std::size_t i = 0; i < static_cast<std::size_t>(p.size()); ++i) {
    ASSERT_EQ(q.position[i], p.position[i]);  // bitwise
    ASSERT_EQ(q.velocity[i], p.velocity[i]);
    ASSERT_EQ(q.angular_velocity[i], p.angular_velocity[i]);
    ASSERT_EQ(q.radius[i], p.radius[i]);
    ASSERT_EQ(q.material[i], p.material[i]);
    ASSERT_EQ(q.id[i], p.id[i]);
    ASSERT_EQ(q.flags[i], p.flags[i]);
    // Masses are rebuilt from the loading scene's densities.
    ASSERT_EQ(q.mass[i], de::sphere_mass(p.radius[i], mats_[p.material[i]].density));
    ASSERT_EQ(q.inertia[i], p.inertia[i]);
  }
  ASSERT_TRUE(back_meta.box.has_value());
  EXPECT_EQ(back_meta.box->min(), meta.box->min());
  EXPECT_EQ(back_meta.box->max(), meta.box->max());
  EXPECT_EQ(back_meta.description, meta.description);
  EXPECT_EQ(back_meta.values, meta.values);
}

TEST_F(SampleIo, TextRoundTripIsExactForPositionsAndRadii) {
  const de::ParticleSet p = random_particles(100);
  const std::string path = file("sample.txt");
  io::save_sample(path, p);
  const de::ParticleSet q = io::load_sample(path, mats_, 1);
  ASSERT_EQ(q.size(), p.size());
  for (std::size_t i = 0; i < static_cast<std::size_t>(p.size()); ++i) {
    ASSERT_EQ(q.position[i], p.position[i]);
    ASSERT_EQ(q.radius[i], p.radius[i]);
    ASSERT_EQ(q.material[i], 1);  // the material asked for
    ASSERT_EQ(q.mass[i], de::sphere_mass(p.radius[i], 7800.0));
  }
}

TEST_F(SampleIo, LoadSampleDispatchesOnTheExtension) {
  const de::ParticleSet p = random_particles(10);
  io::save_sample(file("a.HDF5"), p);
  EXPECT_TRUE(io::is_hdf5_path(file("a.HDF5")));
  EXPECT_FALSE(io::is_hdf5_path(file("a.txt")));
  const de::ParticleSet q = io::load_sample(file("a.HDF5"), mats_);
  EXPECT_EQ(q.id, p.id);  // ids survive only in HDF5
}

TEST_F(SampleIo, RefusesToOverwriteUnlessAsked) {
  const de::ParticleSet p = random_particles(5);
  for (const std::string name : {"s.h5", "s.txt"}) {
    io::save_sample(file(name), p);
    EXPECT_THROW(io::save_sample(file(name), p), InputError) << name;
    EXPECT_NO_THROW(io::save_sample(file(name), p, {}, /*overwrite=*/true)) << name;
  }
}

TEST_F(SampleIo, MalformedFilesGiveInputErrorsNamingTheFile) {
  auto expect_input_error = [](const std::function<void()>& f, const std::string& path) {
    try {
      f();
      ADD_FAILURE() << "no exception for " << path;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  // Not an HDF5 file at all.
  const std::string fake = file("fake.h5");
  std::ofstream(fake) << "this is not HDF5\n";
  expect_input_error([&] { io::load_sample(fake, mats_); }, fake);
  // An HDF5 sample cut in half (a crash without the rename protocol).
  const std::string cut = file("cut.h5");
  io::write_sample_hdf5(cut, random_particles(2000));
  fs::resize_file(cut, fs::file_size(cut) / 2);
  expect_input_error([&] { io::load_sample(cut, mats_); }, cut);
  // A material id the loading scene does not have.
  const std::string two = file("two_materials.h5");
  io::write_sample_hdf5(two, random_particles(4));
  de::MaterialTable one;
  one.add(de::Material{});
  expect_input_error([&] { io::read_sample_hdf5(two, one); }, two);
  // Text: a line with three numbers.
  const std::string bad = file("bad.txt");
  std::ofstream(bad) << "0 0 0 0.001\n1 2 3\n";
  expect_input_error([&] { io::load_sample(bad, mats_); }, bad);
  // Missing file.
  expect_input_error([&] { io::load_sample(file("missing.h5"), mats_); }, file("missing.h5"));
}
