// Checkpoint and restore (DESIGN §1.1, §6): a run stopped after N cycles,
// written with checkpoint() and continued in a fresh Simulation by
// restore(), must go on bitwise as the uninterrupted run — the Spheral
// restart test. Bitwise, not within a tolerance: the step is deterministic,
// so any difference means an array the next cycle reads was not carried.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "api/simulation.hpp"
#include "fem/element_forces.hpp"
#include "verification/model_runner.hpp"

namespace crater {
namespace {

// Every column but the wall time, bit for bit.
void expect_same_rows(const std::vector<HistoryRow>& a, const std::vector<HistoryRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t r = 0; r < a.size(); ++r)
    for (std::size_t k = 0; k < kHistoryCount; ++k) {
      if (kHistoryNames[k] == "wall_time") continue;
      EXPECT_EQ(std::memcmp(&a[r][k], &b[r][k], sizeof(double)), 0)
          << "row " << r << " " << kHistoryNames[k] << ": " << a[r][k] << " against " << b[r][k];
    }
}

template <class T>
void expect_same_bits(const std::vector<T>& a, const std::vector<T>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  // memcmp of two empty vectors' null data pointers is undefined (UBSan).
  if (!a.empty()) EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(T)), 0) << what;
}

void expect_same_fields(const FieldSnapshot& a, const FieldSnapshot& b) {
  expect_same_bits(a.nodes, b.nodes, "nodes");
  expect_same_bits(a.velocities, b.velocities, "velocities");
  expect_same_bits(a.elements, b.elements, "elements");
  expect_same_bits(a.damage, b.damage, "damage");
  expect_same_bits(a.effective_stress, b.effective_stress, "effective_stress");
  expect_same_bits(a.particles.positions, b.particles.positions, "particle positions");
  expect_same_bits(a.particles.velocities, b.particles.velocities, "particle velocities");
  expect_same_bits(a.particles.active, b.particles.active, "particle states");
}

struct Continued {
  std::vector<HistoryRow> history;
  FieldSnapshot fields;
};

Continued continue_for(Simulation& simulation, long cycles) {
  for (long c = 0; c < cycles && simulation.step(); ++c) {}
  EXPECT_NE(simulation.result().status, RunStatus::failed) << simulation.result().message;
  return {simulation.history(), simulation.snapshot()};
}

// Runs `json` to the checkpoint (`ready` says when), checkpoints, continues
// `after` cycles; then a fresh Simulation restores and continues as long.
void check_restart(const std::string& json, const std::function<bool(const Simulation&)>& ready, long after) {
  const std::filesystem::path path = testing::unique_result_path("checkpoint");
  Simulation original(parse_spec_json(json));
  long before = 0;
  while (!ready(original)) {
    ASSERT_TRUE(original.step()) << "the run ended before the checkpoint: " << original.result().message;
    ++before;
  }
  original.checkpoint(path);
  const Continued uninterrupted = continue_for(original, after);

  Simulation restored(parse_spec_json(json));
  restored.restore(path);
  EXPECT_EQ(restored.cycle(), before);
  const Continued resumed = continue_for(restored, after);
  expect_same_rows(uninterrupted.history, resumed.history);
  expect_same_fields(uninterrupted.fields, resumed.fields);

  // The checkpoint itself leaves the run alone: a run never checkpointed
  // goes the same way.
  Simulation plain(parse_spec_json(json));
  const Continued never = continue_for(plain, before + after);
  expect_same_rows(uninterrupted.history, never.history);
  std::filesystem::remove(path);
}

TEST(Checkpoint, TaylorBarContinuesBitwise) {
  const std::string taylor =
      R"({"rigidWall": {"impactVelocity": 227, "body": {"cylinder": {"diameter": 0.0064, "length": 0.0324},)"
      R"( "material": {"density": 8930, "bilinear": {"youngsModulus": 1.17e11, "poissonRatio": 0.35,)"
      R"( "yieldStress": 4e8, "tangentModulus": 1e8}}}}, "numerics": {"elementSize": 0.0012}})";
  // Mid-impact: the wall is pressing and the bar is yielding.
  check_restart(taylor, [](const Simulation& s) { return s.cycle() >= 300; }, 300);
}

TEST(Checkpoint, PenetrationWithActiveParticlesAndContactPairsContinuesBitwise) {
  const std::string shot =
      R"({"penetration": {"impactVelocity": 800, "erosion": "EROSION_TO_SPH", "target": {"box":)"
      R"( {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}}, "numerics": {"elementSize": 0.0015}})";
  // Once particles are active and the nose is in contact (its contact work
  // growing), with 30 cycles of carried pair state behind the checkpoint.
  long since = -1;
  check_restart(
      shot,
      [&](const Simulation& s) {
        if (s.cycle() % 10 != 0) return false;  // a sample sums every array: not every cycle
        const HistoryRow row = s.sample();
        if (since < 0 && row[history_index("active_particles")] > 0 && row[history_index("contact_energy")] > 0)
          since = s.cycle();
        return since >= 0 && s.cycle() >= since + 30;
      },
      400);
}

TEST(Checkpoint, SelectiveReducedShotContinuesBitwise) {
  // The eight Gauss points' stress and history, and which elements fell
  // back to one point, are state the checkpoint must carry.
  const std::string shot =
      R"({"penetration": {"impactVelocity": 500, "erosion": "EROSION_OFF", "target": {"box":)"
      R"( {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}}, "numerics": {"elementSize": 0.0015,)"
      R"( "elementFormulation": "ELEMENT_SELECTIVE_REDUCED"}})";
  check_restart(shot, [](const Simulation& s) { return s.cycle() >= 300; }, 300);
}

TEST(Checkpoint, SubcycledShotContinuesBitwise) {
  // The subcycled elements and nodes, each node's last tick and its held
  // force are state the checkpoint must carry (fem/subcycling); checkpointed
  // once elements are subcycled.
  const std::string shot =
      R"({"penetration": {"impactVelocity": 1400, "erosion": "EROSION_OFF", "target": {"box":)"
      R"( {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}}, "numerics": {"elementSize": 0.0015,)"
      R"( "subcycleBelow": 0.25}})";
  {
    testing::ModelRunner run(shot);
    run.run_until(1.0, [&] { return run.cycle() >= 300; });
    ASSERT_GT(run.model->packages.elements->subcycling().element_count(), 0) << "subcycled at the checkpoint";
  }
  check_restart(shot, [](const Simulation& s) { return s.cycle() >= 300; }, 200);
}

TEST(Checkpoint, NonlocalDamageShotContinuesBitwise) {
  // The nonlocal lists are not in the checkpoint: a restored run rebuilds
  // them from its own undeformed mesh, and must find the same ones.
  const std::string shot =
      R"({"penetration": {"impactVelocity": 800, "erosion": "EROSION_TO_SPH", "target": {"box":)"
      R"( {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}}, "numerics": {"elementSize": 0.0015,)"
      R"( "nonlocalDamageLength": 0.003}})";
  check_restart(shot, [](const Simulation& s) { return s.cycle() >= 200; }, 200);
}

// Every dataset of a result file (a group's members, recursively) with its
// raw bytes, the wall-clock ones left out: they time the machine.
void collect_datasets(hid_t group, const std::string& prefix, std::map<std::string, std::vector<char>>& out) {
  hsize_t count = 0;
  H5Gget_num_objs(group, &count);
  for (hsize_t i = 0; i < count; ++i) {
    char name[256];
    H5Gget_objname_by_idx(group, i, name, sizeof name);
    const std::string path = prefix + "/" + name;
    if (H5Gget_objtype_by_idx(group, i) == H5G_GROUP) {
      const hid_t child = H5Gopen2(group, name, H5P_DEFAULT);
      collect_datasets(child, path, out);
      H5Gclose(child);
      continue;
    }
    if (path == "/history/wall_time") continue;
    const hid_t set = H5Dopen2(group, name, H5P_DEFAULT);
    std::vector<char> bytes(H5Dget_storage_size(set));
    if (!bytes.empty()) H5Dread(set, H5Dget_type(set), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    out[path] = std::move(bytes);
    H5Dclose(set);
  }
}

std::map<std::string, std::vector<char>> datasets_of(const std::filesystem::path& path) {
  std::map<std::string, std::vector<char>> out;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(file, 0) << path;
  if (file < 0) return out;
  collect_datasets(file, "", out);
  H5Fclose(file);
  return out;
}

// Suspends the run it observes at its `at`-th history sample.
class SuspendAt final : public RunObserver {
 public:
  SuspendAt(Simulation& simulation, std::size_t at) : simulation_(simulation), at_(at) {}
  void on_sample(const HistoryRow&) override {
    if (++samples_ == at_) simulation_.suspend();
  }
  void on_checkpoint(double time, double, std::uintmax_t bytes) override {
    checkpoints_.push_back(time);
    EXPECT_GT(bytes, 0u);
  }
  std::vector<double> checkpoints_;

 private:
  Simulation& simulation_;
  std::size_t at_, samples_ = 0;
};

// DESIGN §6: a run suspended with a checkpoint and resumed in a fresh
// Simulation writes the same result file as one never interrupted: the same
// history and the same field snapshots, those taken before the checkpoint
// included, bit for bit.
TEST(Checkpoint, ObliqueShotInAHalfModelContinuesBitwise) {
  // A 40° shot into SPH: the half model's mirror, the tilted projectile and
  // its pitch reference (rebuilt from the spec, not stored) must resume as
  // the uninterrupted run continues.
  const std::string shot =
      R"({"penetration": {"impactVelocity": 800, "obliquity": 40, "erosion": "EROSION_TO_SPH", "target": {"box":)"
      R"( {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}}, "numerics": {"elementSize": 0.0015}})";
  check_restart(
      shot,
      [](const Simulation& s) {
        if (s.cycle() % 10 != 0) return false;
        return s.sample()[history_index("active_particles")] > 0 && s.cycle() >= 150;
      },
      200);
}

TEST(Checkpoint, SuspendedRunResumesToTheSameResultFile) {
  const std::string taylor =
      R"({"rigidWall": {"impactVelocity": 227, "body": {"cylinder": {"diameter": 0.0064, "length": 0.0324},)"
      R"( "material": {"density": 8930, "bilinear": {"youngsModulus": 1.17e11, "poissonRatio": 0.35,)"
      R"( "yieldStress": 4e8, "tangentModulus": 1e8}}}}, "numerics": {"elementSize": 0.0016, "endTime": 4e-5},)"
      R"( "output": {"fieldInterval": 5e-6}})";
  const auto plain_path = testing::unique_result_path("suspend-plain");
  Simulation plain(parse_spec_json(taylor));
  ASSERT_EQ(plain.run(plain_path).status, RunStatus::completed);

  const CheckpointPolicy policy{testing::unique_result_path("suspend-dir"), 1e9};
  const auto resumed_path = testing::unique_result_path("suspend-resumed");
  Simulation first(parse_spec_json(taylor));
  SuspendAt suspend(first, 17);  // past three field snapshots
  const RunResult stopped = first.run(resumed_path, &suspend, &policy);
  ASSERT_EQ(stopped.status, RunStatus::suspended) << stopped.message;
  EXPECT_FALSE(std::filesystem::exists(resumed_path)) << "a suspended run writes no result";
  ASSERT_EQ(suspend.checkpoints_.size(), 1u);
  EXPECT_TRUE(std::filesystem::exists(policy.checkpoint_file()));

  Simulation second(parse_spec_json(taylor));
  second.restore(policy.checkpoint_file());
  EXPECT_EQ(second.time(), suspend.checkpoints_[0]);
  EXPECT_EQ(second.history().size(), 17u);
  ASSERT_EQ(second.run(resumed_path, nullptr, &policy).status, RunStatus::completed);
  EXPECT_FALSE(std::filesystem::exists(policy.directory)) << "the checkpoint outlived its job";

  const auto expected = datasets_of(plain_path);
  const auto actual = datasets_of(resumed_path);
  EXPECT_GT(expected.count("/fields/3/nodes"), 0u);
  ASSERT_EQ(expected.size(), actual.size());
  for (const auto& [name, bytes] : expected) {
    ASSERT_TRUE(actual.count(name)) << name;
    EXPECT_TRUE(actual.at(name) == bytes) << name << " differs";
  }
  for (const auto& path : {plain_path, resumed_path}) {
    std::filesystem::remove(path);
    std::filesystem::remove(std::filesystem::path(path).replace_extension(".xdmf"));
  }
}

TEST(Checkpoint, RefusesACheckpointOfAnotherSpec) {
  const std::filesystem::path path = testing::unique_result_path("checkpoint-other");
  Simulation a(parse_spec_json(R"({"rigidWall": {"impactVelocity": 50}})"));
  a.step();
  a.checkpoint(path);
  Simulation b(parse_spec_json(R"({"rigidWall": {"impactVelocity": 60}})"));
  EXPECT_THROW(b.restore(path), std::runtime_error);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace crater
