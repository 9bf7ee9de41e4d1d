// The runner's frame sink (issue 8) on a real Simulation with a moving rigid mesh: what it
// writes is what the simulation held at each captured frame (positions, displacements, held
// flags, the body's surface at its pose), and the VTK export writes those frames.
#include "runner/snapshot_capture.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "runner/vtk_export.h"
#include "solver/mesh.h"
#include "solver/rigid_body.h"
#include "solver/simulation.h"

namespace demcal::runner {
namespace {

namespace fs = std::filesystem;

std::unique_ptr<solver::Simulation> two_spheres_and_a_moving_plate() {
  solver::Particles p;
  p.add(0, 0, 2e-3, 1e-3, 1, 0, 0);
  p.add(0, 0, 4e-3, 1e-3, 1, 0, 0);  // touching the first: one rod
  p.vz[0] = 0.5;
  solver::SimulationOptions o;
  o.material.density = 7850;
  o.packing_fraction = 1;
  o.heat.enabled = false;
  o.time_step = 1e-8;
  auto created = solver::Simulation::create(std::move(p), o);
  EXPECT_TRUE(created.ok()) << created.error().message();
  auto sim = created ? std::move(created).value() : nullptr;
  solver::KinematicMotion motion;
  motion.velocity = Eigen::Vector3d(1.0, 0, 0);
  const auto added = sim->add_body(solver::RigidBody::kinematic(solver::make_rectangle(5e-3, 5e-3),
                                                                Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                                                                motion));
  EXPECT_TRUE(added.ok()) << added.error().message();
  const std::uint32_t held[] = {1};
  sim->fix(held);
  return sim;
}

TEST(SnapshotCapture, FramesHoldTheStateOfTheSimulationAndTheBodyAtItsPose) {
  const fs::path dir = fs::temp_directory_path() / ("demcal_capture_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "s.h5").string();
  auto sim = two_spheres_and_a_moving_plate();
  auto writer = db::SnapshotWriter::create(path);
  ASSERT_TRUE(writer);
  SnapshotCapture capture(std::move(writer).value(), "every=100");
  std::vector<double> z0, body_x;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(capture.capture(*sim), "");
    z0.push_back(sim->particles().z[0]);
    body_x.push_back(sim->bodies()[0].to_world(sim->bodies()[0].mesh().vertices[0]).x());
    for (int s = 0; s < 100; ++s) sim->step();
  }
  ASSERT_TRUE(capture.finish());
  auto index = db::read_snapshot_index(path);
  ASSERT_TRUE(index) << index.error().message;
  EXPECT_EQ(index->particles, 2u);
  EXPECT_EQ(index->rods, sim->rods().size());
  EXPECT_EQ(index->step, (std::vector<std::int64_t>{0, 100, 200}));
  ASSERT_EQ(index->body_triangles.size(), 1u);
  EXPECT_EQ(index->body_triangles[0], sim->bodies()[0].mesh().triangles.size());
  for (std::size_t k = 0; k < 3; ++k) {
    auto f = db::read_snapshot_frame(path, k);
    ASSERT_TRUE(f) << f.error().message;
    EXPECT_EQ(f->position[2], z0[k]);
    EXPECT_EQ(f->displacement[2], z0[k] - 2e-3);
    EXPECT_EQ(f->held, (std::vector<std::uint8_t>{0, 1}));
    EXPECT_EQ(f->body_vertices[0][0], body_x[k]);  // the plate at its pose in that frame
  }
  EXPECT_GT(body_x[2], body_x[0]);  // it moved
  VtkExportSummary summary;
  ASSERT_EQ(export_vtk(path, (dir / "vtk").string(), &summary), "");
  EXPECT_EQ(summary.frames, 3u);
  EXPECT_TRUE(fs::exists(dir / "vtk" / "body_0_000002.vtk"));
  std::ifstream pvd(dir / "vtk" / "snapshots.pvd");
  std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("name=\"body_0\" file=\"body_0_000001.vtk\""), std::string::npos) << text;
  ASSERT_TRUE(db::write_xdmf(path, (dir / "s.xdmf").string()));
  const std::string check = "/usr/bin/python3 " + std::string(DEMCAL_SOURCE_DIR) + "/tests/viz/check_xdmf.py " +
                            (dir / "s.xdmf").string() + " --min-frames 3 --grids particles,rods,body_0";
  EXPECT_EQ(std::system(check.c_str()), 0) << check;
  fs::remove_all(dir);
}

TEST(SnapshotCapture, SchedulesReadBackFromTheirText) {
  auto every = parse_snapshot_schedule("every=200");
  ASSERT_TRUE(every);
  EXPECT_EQ(every->kind, solver::SnapshotSchedule::Kind::kEvery);
  EXPECT_EQ(every->n, 200u);
  EXPECT_EQ(to_string(*every), "every=200");
  EXPECT_EQ(to_string(*parse_snapshot_schedule("frames=50")), "frames=50");
  for (const char* bad : {"", "every", "every=", "every=0", "frames=1", "frames=5x", "each=3", "every=-1"}) {
    EXPECT_FALSE(parse_snapshot_schedule(bad)) << bad;
  }
}

}  // namespace
}  // namespace demcal::runner
