// Nothing already written is lost or overwritten (issue 5): fedem-run refuses an existing
// output, or a --resume without a checkpoint, before it reads the sample or prepares one, and
// leaves the output and any checkpoint next to it as they were.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "unit/cli/cli_support.hpp"

namespace {

using fedem::test::read_file;
using fedem::test::run_fedem;
using fedem::test::ScratchDir;
using fedem::test::write_file;

// A coupled case whose sample is packed by radius expansion at start-up (fedem-run prints a
// "sample: packed" line once the packing has run).
const char* const kPackedCoupled =
    "run: {threads: 1}\n"
    "materials:\n"
    "  particle: {young_modulus: 1.0e8, friction_angle: 30, density: 2650}\n"
    "  wall: {young_modulus: 1.0e8}\n"
    "  interface: {young_modulus: 1.0e8, friction_angle: 40}\n"
    "  structure: {young_modulus: 1.0e9}\n"
    "sample:\n"
    "  source: generate\n"
    "  generate: {box_min: [0, 0, 0], box_max: [0.04, 0.03, 0.03], method: pack, distribution: normal,\n"
    "             mean_radius: 2.0e-3, radius_spread: 2.0e-4, seed: 5}\n"
    "box: {min: [0, 0, 0], max: [0.04, 0.03, 0.03]}\n"
    "fe:\n"
    "  mesh: geogrid\n"
    "  geogrid: {length: 0.03, width: 0.03, longitudinal_count: 2, transverse_count: 2, elements_along: 2,\n"
    "            origin: [0.005, 0, 0.015]}\n"
    "  fixed: [{set: far_end}]\n"
    "coupling: {n_substeps: 4}\n"
    "stages: [{name: pull, clamp: {velocity: 0.01, displacement: 1.0e-4, direction: [-1, 0, 0]},\n"
    "          limits: {max_steps: 40}}]\n";

TEST(OutputProtection, ExistingOutputIsRefusedBeforeTheSampleIsPrepared) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), kPackedCoupled);
  // The same case with a new output prepares its sample (and, interrupted at once, writes a
  // checkpoint): the "sample:" line below is what a preparation prints.
  const auto fresh = run_fedem(dir.path().string(), "case.yaml -o new.h5 --test-interrupt-at-step 0");
  ASSERT_EQ(fresh.status, 130) << fresh.output;
  ASSERT_NE(fresh.output.find("sample: packed"), std::string::npos) << fresh.output;
  ASSERT_TRUE(std::filesystem::exists(dir.file("new.h5.checkpoint")));

  write_file(dir.file("out.h5"), "precious");
  write_file(dir.file("out.h5.checkpoint"), "saved");
  const auto before = std::filesystem::last_write_time(dir.file("out.h5"));
  const auto before_checkpoint = std::filesystem::last_write_time(dir.file("out.h5.checkpoint"));
  const std::size_t entries = dir.entries();
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("out.h5: the output file exists (use --overwrite to replace it, or --resume)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("sample:"), std::string::npos) << "a sample was prepared:\n" << r.output;
  EXPECT_EQ(read_file(dir.file("out.h5")), "precious");
  EXPECT_EQ(read_file(dir.file("out.h5.checkpoint")), "saved");
  EXPECT_EQ(std::filesystem::last_write_time(dir.file("out.h5")), before);
  EXPECT_EQ(std::filesystem::last_write_time(dir.file("out.h5.checkpoint")), before_checkpoint);
  EXPECT_EQ(dir.entries(), entries);  // no partial output, no new checkpoint
}

TEST(OutputProtection, ResumeWithoutACheckpointIsRefusedBeforeTheSampleIsPrepared) {
  ScratchDir dir;
  write_file(dir.file("case.yaml"), kPackedCoupled);
  write_file(dir.file("out.h5"), "precious");
  const auto r = run_fedem(dir.path().string(), "case.yaml -o out.h5 --resume");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("out.h5: no checkpoint (out.h5.checkpoint) to resume from"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("sample:"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(dir.file("out.h5")), "precious");
  EXPECT_EQ(dir.entries(), 2u);
}

}  // namespace
