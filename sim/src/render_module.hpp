#pragma once
// The interface between safeplan_sim and its OSMesa rendering module (issue 11).
//
// OSMesa drags libLLVM, libz3, libxml2, ICU and a dozen more libraries into any process that
// links it: about 80 ms of relocation, page faults and static initialisers at every start,
// which `safeplan plan` (and any other process that never draws) paid for nothing. So the
// OpenGL code lives in a module of its own (libsafeplan_render_osmesa.so, a CMake MODULE
// library) that the Renderer loads with dlopen() when the first one is made
// (loadRenderModule()), and the rest of safeplan_sim never sees an OpenGL symbol.
//
// The boundary is C and plain data only, so that the module needs nothing of the project's
// libraries (its own copy of them would be a second, diverging state): the Renderer turns a
// SceneView into a flat list of shapes with their poses and colours, the module draws them.
// kRenderModuleVersion changes with any change of these structs.
#include <cstddef>
#include <cstdint>

inline constexpr std::uint32_t kRenderModuleVersion = 3;  // 2: convex shapes' triangles; 3: one path per tip (issue 12)
/// The one symbol the module exports: `const SafeplanRenderModule* safeplan_render_module()`.
inline constexpr const char* kRenderModuleEntry = "safeplan_render_module";

extern "C" {

enum SafeplanGlShapeType : std::int32_t {
  kSafeplanGlBox = 0,       ///< size = full edge lengths
  kSafeplanGlSphere = 1,    ///< radius
  kSafeplanGlCylinder = 2,  ///< radius, length along z, centred
  kSafeplanGlCapsule = 3,   ///< radius, length along z without the caps, centred
  kSafeplanGlConvex = 4,    ///< triangles [first_triangle, first_triangle + triangle_count) of the frame
};

/// One shape to draw: its pose in the root frame (4x4, column-major, as OpenGL wants it) and
/// its colour (RGB in [0, 1]).
struct SafeplanGlShape {
  double root_T_shape[16];
  float colour[3];
  std::int32_t type;
  double size[3];
  double radius;
  double length;
  std::size_t first_triangle;  ///< convex only: into SafeplanGlFrame::triangle_xyz
  std::size_t triangle_count;  ///< convex only
};

/// One frame: everything in the robot's root frame, the camera as gluLookAt takes it.
struct SafeplanGlFrame {
  const SafeplanGlShape* shapes;
  std::size_t shape_count;
  /// Every convex shape's triangles, one after the other: 9 numbers each (x, y, z of its three
  /// corners, counter-clockwise seen from outside), in its shape's frame. Drawn flat: one
  /// normal per triangle, from its corners.
  const double* triangle_xyz;
  std::size_t triangle_count;
  /// The planned end-effector paths, one line strip per tip of the group (both arms: two):
  /// x, y, z of every point, strip after strip; strip i has path_strip_points[i] points.
  const double* path_xyz;
  std::size_t path_points;  ///< all strips' points
  const std::size_t* path_strip_points;
  std::size_t path_strips;
  float path_colour[3];
  float background[3];
  float floor_light[3], floor_dark[3];
  double floor_z;
  double camera_position[3], camera_target[3], camera_up[3];
  double light_direction[3];  ///< unit vector towards the (directional) light
  double fov_degrees;
  double near_plane, far_plane;
};

/// The module's functions. Errors are written to `error` (NUL-terminated, at most
/// `error_size` bytes).
struct SafeplanRenderModule {
  std::uint32_t version;  ///< kRenderModuleVersion of the module's build
  /// An off-screen context drawing into `rgba` (width x height x 4 bytes, row 0 at the top),
  /// or null with the reason in `error`.
  void* (*create)(int width, int height, std::uint8_t* rgba, char* error, std::size_t error_size);
  /// Draws `frame` into `rgba` (the buffer given to create(), or one of the same size);
  /// false with the reason in `error`.
  bool (*render)(void* context, const SafeplanGlFrame* frame, std::uint8_t* rgba, char* error, std::size_t error_size);
  void (*destroy)(void* context);
};

}  // extern "C"

namespace safeplan::sim {

/// The rendering module, loaded on the first call and kept for the life of the process
/// (never unloaded: Mesa's own state outlives its contexts). Looked for, in this order, at
/// $SAFEPLAN_RENDER_MODULE when it is set (and nowhere else then), next to the running
/// executable, and where the build put it (SAFEPLAN_RENDER_MODULE_PATH). Throws
/// std::runtime_error naming every place tried and why it failed.
const SafeplanRenderModule& loadRenderModule();

}  // namespace safeplan::sim
