#pragma once
// A rigid triangle mesh in body coordinates: the tool, anvils and striker of the chapter's
// virtual tests (section 14.3.2.5: "the tool surface is described by triangle elements
// interacting with the spheres ... based on the Hertz force law"). A RigidBody places it in
// the world; MeshContacts finds the spheres touching it.
//
// Contract: triangles are wound counter-clockwise seen from outside, so that
// (b - a) x (c - a) points out of the body; `normals` holds that unit normal per triangle.
// Closed meshes from the builders below are convex (every builder makes a box or a prism of
// a convex profile), which is what makes MeshContacts' "one contact per particle and body,
// at the nearest point of the whole mesh" rule free of double counting at shared edges and
// vertices (see mesh_contact.h). Units: metres.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "solver/parameter_error.h"
#include "solver/result.h"

namespace demcal::solver {

class Mesh {
 public:
  std::vector<Eigen::Vector3d> vertices;        // [m], body coordinates
  std::vector<std::array<int, 3>> triangles;    // vertex indices, outward winding
  std::vector<Eigen::Vector3d> normals;         // outward unit normal per triangle

  // Appends a vertex and returns its index.
  int add_vertex(const Eigen::Vector3d& v);
  void add_triangle(int a, int b, int c);

  // Computes normals, bounds and the triangle index; builders call it, a hand-made mesh must
  // call it once after its last add_triangle. Triangles of zero area get a zero normal and
  // are still found by the closest-point search (as segments).
  void finalize();

  [[nodiscard]] std::size_t size() const noexcept { return triangles.size(); }
  [[nodiscard]] const Eigen::Vector3d& lower() const noexcept { return lo_; }   // bounding box [m]
  [[nodiscard]] const Eigen::Vector3d& upper() const noexcept { return hi_; }
  [[nodiscard]] Eigen::Vector3d vertex(int triangle, int corner) const {
    return vertices[static_cast<std::size_t>(triangles[static_cast<std::size_t>(triangle)][static_cast<std::size_t>(corner)])];
  }

  // Indices of the triangles whose bounding boxes may overlap the box [lo, hi] (body
  // coordinates), sorted and without repeats, written into `out` (cleared first; its
  // capacity is reused, so a warmed-up caller does not allocate).
  void candidates(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::vector<int>& out) const;

 private:
  // A uniform grid over the bounding box; cell c holds cell_items_[cell_start_[c] ..
  // cell_start_[c+1]). Built once in finalize(): the mesh never deforms.
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero(), hi_ = Eigen::Vector3d::Zero();
  double cell_ = 1.0;
  std::array<int, 3> cells_{1, 1, 1};
  std::vector<int> cell_start_, cell_items_;
};

// ---- builders (body coordinates; place them with a RigidBody pose) ----------------------

// Box [-hx, hx] x [-hy, hy] x [-hz, hz], 12 triangles.
[[nodiscard]] Mesh make_box(const Eigen::Vector3d& half_extents);

// Rectangle [-hx, hx] x [-hy, hy] in the plane z = 0 with its normal along +z (one-sided: a
// sphere is pushed back to the +z side). 2 triangles.
[[nodiscard]] Mesh make_rectangle(double half_x, double half_y);

// A convex polygon `profile` in the body x-z plane, listed counter-clockwise (x right, z up),
// extruded along y over [-half_width, half_width]. Refused when it has fewer than 3 points,
// is not strictly convex and counter-clockwise, or half_width <= 0.
[[nodiscard]] Result<Mesh, ParameterError> make_prism(const std::vector<Eigen::Vector2d>& profile, double half_width);

// Cylinder of `radius` about the body y axis, y in [-half_length, half_length]: a prism of
// a regular polygon with `segments` vertices on the circle (inscribed, so the faceted surface
// lies at most radius*(1 - cos(pi/segments)) inside the true one: 0.5% of the radius at 32).
// For the Charpy striker edge and the anvils' rounded edges.
[[nodiscard]] Result<Mesh, ParameterError> make_cylinder(double radius, double half_length, int segments);

// A striker edge (ISO 148-1: 2 mm radius, 30 degrees included angle): a wedge pointing down
// (-z) whose two faces open symmetrically at included_angle and meet in a circular edge of
// tip_radius (segments facets, vertices on the arc) whose lowest point is the body origin;
// the wedge is cut off flat at `height` above it, extruded along y over [-half_width,
// half_width]. Refused unless tip_radius > 0, included_angle in (0, 180), segments >= 1 and
// height above the arc's tangent points.
[[nodiscard]] Result<Mesh, ParameterError> make_rounded_wedge(double tip_radius, double included_angle, double height,
                                                              double half_width, int segments);

// The tool of orthogonal cutting (Fig. 14.15/14.16), a prism along y over [-half_width,
// half_width]. Body frame: the tool cuts in +x, z is up; the wedge's (virtual, sharp) tip is
// at the origin; the rake face rises from the tip leaning back by rake_angle from the +z axis
// (positive rake leans away from the cutting direction), the flank face runs back from the
// tip rising by clearance_angle above the -x axis. A positive edge_radius rounds the tip
// with a circular arc tangent to both faces (edge_segments facets); the edge then lies
// slightly above and behind the origin (cutting_tool_lowest_point() gives where). The back of
// the profile is closed by a vertical and a horizontal face.
struct CuttingToolSpec {
  double rake_angle = 8.0;         // [deg], chapter's alpha; must satisfy rake + clearance < 90
  double clearance_angle = 4.0;    // [deg], chapter's gamma, in [0, 90)
  double edge_radius = 0.0;        // [m], 0 = sharp
  double rake_face_length = 1e-3;  // [m], from the tip along the rake face
  double flank_face_length = 1e-3; // [m], from the tip along the flank face
  double half_width = 0.5e-3;      // [m], along y
  int edge_segments = 8;           // facets of the rounded edge

  [[nodiscard]] std::optional<ParameterError> validate() const;
};
[[nodiscard]] Result<Mesh, ParameterError> make_cutting_tool(const CuttingToolSpec& spec);

// The tool's cutting-edge point in body coordinates: the virtual tip (origin) when sharp,
// else the lowest point of the rounded edge (the point that sets the depth of cut).
[[nodiscard]] Eigen::Vector3d cutting_tool_lowest_point(const CuttingToolSpec& spec);

}  // namespace demcal::solver
