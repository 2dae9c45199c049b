// libsafeplan_render_osmesa.so: the OpenGL half of the Renderer (render_module.hpp says why it
// is a module of its own). Off-screen rendering with OSMesa (software OpenGL, no display)
// and GLU's quadrics; it knows nothing of the project but the plain structs of
// render_module.hpp.
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glu.h>

#include <cstdio>

#include "render_module.hpp"

namespace {

void setError(char* error, std::size_t size, const char* text) {
  if (error && size > 0) std::snprintf(error, size, "%s", text);
}

void setColour(const float c[3]) { glColor3f(c[0], c[1], c[2]); }

void drawBox(const double size[3]) {
  const double x = 0.5 * size[0], y = 0.5 * size[1], z = 0.5 * size[2];
  glBegin(GL_QUADS);
  glNormal3d(1, 0, 0);
  glVertex3d(x, -y, -z), glVertex3d(x, y, -z), glVertex3d(x, y, z), glVertex3d(x, -y, z);
  glNormal3d(-1, 0, 0);
  glVertex3d(-x, -y, -z), glVertex3d(-x, -y, z), glVertex3d(-x, y, z), glVertex3d(-x, y, -z);
  glNormal3d(0, 1, 0);
  glVertex3d(-x, y, -z), glVertex3d(-x, y, z), glVertex3d(x, y, z), glVertex3d(x, y, -z);
  glNormal3d(0, -1, 0);
  glVertex3d(-x, -y, -z), glVertex3d(x, -y, -z), glVertex3d(x, -y, z), glVertex3d(-x, -y, z);
  glNormal3d(0, 0, 1);
  glVertex3d(-x, -y, z), glVertex3d(x, -y, z), glVertex3d(x, y, z), glVertex3d(-x, y, z);
  glNormal3d(0, 0, -1);
  glVertex3d(-x, -y, -z), glVertex3d(-x, y, -z), glVertex3d(x, y, -z), glVertex3d(x, -y, -z);
  glEnd();
}

// Triangles [first, first + count) of `xyz` (9 numbers each), flat: a triangle's normal is
// the cross product of its edges (outward, its corners being counter-clockwise seen from
// outside; GL_NORMALIZE makes it unit), the same at its three corners, so that each face of a
// convex shape is lit evenly and the edges between faces show.
void drawTriangles(const double* xyz, std::size_t first, std::size_t count) {
  glBegin(GL_TRIANGLES);
  for (std::size_t t = first; t < first + count; ++t) {
    const double* a = xyz + 9 * t;
    const double* b = a + 3;
    const double* c = a + 6;
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    glNormal3d(u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]);
    glVertex3dv(a), glVertex3dv(b), glVertex3dv(c);
  }
  glEnd();
}

struct Context {
  OSMesaContext context = nullptr;
  GLUquadric* quadric = nullptr;
  int width = 0, height = 0;

  void drawShape(const SafeplanGlShape& s, const SafeplanGlFrame& f) {
    switch (s.type) {
      case kSafeplanGlConvex:
        if (s.first_triangle + s.triangle_count <= f.triangle_count) drawTriangles(f.triangle_xyz, s.first_triangle, s.triangle_count);
        break;
      case kSafeplanGlBox: drawBox(s.size); break;
      case kSafeplanGlSphere: gluSphere(quadric, s.radius, 24, 16); break;
      case kSafeplanGlCylinder:
      case kSafeplanGlCapsule: {
        glPushMatrix();
        glTranslated(0, 0, -0.5 * s.length);
        gluCylinder(quadric, s.radius, s.radius, s.length, 24, 1);
        if (s.type == kSafeplanGlCylinder) {
          glPushMatrix();
          glRotated(180, 1, 0, 0);  // the bottom cap faces -z
          gluDisk(quadric, 0, s.radius, 24, 1);
          glPopMatrix();
          glTranslated(0, 0, s.length);
          gluDisk(quadric, 0, s.radius, 24, 1);
        } else {
          gluSphere(quadric, s.radius, 24, 12);
          glTranslated(0, 0, s.length);
          gluSphere(quadric, s.radius, 24, 12);
        }
        glPopMatrix();
        break;
      }
      default: break;
    }
  }
};

void* create(int width, int height, std::uint8_t* rgba, char* error, std::size_t error_size) {
  auto* c = new Context;
  c->width = width;
  c->height = height;
  c->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (!c->context) {
    delete c;
    setError(error, error_size, "OSMesa: cannot create an off-screen OpenGL context");
    return nullptr;
  }
  if (!OSMesaMakeCurrent(c->context, rgba, GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(c->context);
    delete c;
    setError(error, error_size, "OSMesa: cannot bind the image buffer");
    return nullptr;
  }
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 at the top, as PNG stores them
  c->quadric = gluNewQuadric();
  gluQuadricNormals(c->quadric, GLU_SMOOTH);
  return c;
}

void destroy(void* context) {
  auto* c = static_cast<Context*>(context);
  if (!c) return;
  if (c->quadric) gluDeleteQuadric(c->quadric);
  if (c->context) OSMesaDestroyContext(c->context);
  delete c;
}

bool render(void* context, const SafeplanGlFrame* f, std::uint8_t* rgba, char* error, std::size_t error_size) {
  auto* c = static_cast<Context*>(context);
  if (!OSMesaMakeCurrent(c->context, rgba, GL_UNSIGNED_BYTE, c->width, c->height)) {
    setError(error, error_size, "OSMesa: cannot bind the image buffer");
    return false;
  }
  glViewport(0, 0, c->width, c->height);
  glClearColor(f->background[0], f->background[1], f->background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  gluPerspective(f->fov_degrees, static_cast<double>(c->width) / c->height, f->near_plane, f->far_plane);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  gluLookAt(f->camera_position[0], f->camera_position[1], f->camera_position[2], f->camera_target[0],
            f->camera_target[1], f->camera_target[2], f->camera_up[0], f->camera_up[1], f->camera_up[2]);

  // Light: white, ambient 0.4 and diffuse 0.6 from above and behind the camera; no specular,
  // so every surface keeps its colour's hue (only its brightness changes).
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_NORMALIZE);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  const GLfloat ambient[] = {0.4f, 0.4f, 0.4f, 1.0f}, diffuse[] = {0.6f, 0.6f, 0.6f, 1.0f}, none[] = {0, 0, 0, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_AMBIENT, none);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, none);
  const GLfloat light_dir[] = {static_cast<GLfloat>(f->light_direction[0]), static_cast<GLfloat>(f->light_direction[1]),
                               static_cast<GLfloat>(f->light_direction[2]), 0.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);

  // Floor: half-metre tiles around the robot.
  glNormal3d(0, 0, 1);
  glBegin(GL_QUADS);
  const double tile = 0.5;
  for (int i = -8; i < 8; ++i) {
    for (int j = -8; j < 8; ++j) {
      setColour(((i + j) & 1) ? f->floor_dark : f->floor_light);
      const double x = i * tile, y = j * tile;
      glVertex3d(x, y, f->floor_z), glVertex3d(x + tile, y, f->floor_z);
      glVertex3d(x + tile, y + tile, f->floor_z), glVertex3d(x, y + tile, f->floor_z);
    }
  }
  glEnd();

  for (std::size_t i = 0; i < f->shape_count; ++i) {
    const SafeplanGlShape& s = f->shapes[i];
    setColour(s.colour);
    glPushMatrix();
    glMultMatrixd(s.root_T_shape);
    c->drawShape(s, *f);
    glPopMatrix();
  }
  if (f->path_strips > 0) {
    glDisable(GL_LIGHTING);
    glLineWidth(3.0f);
    setColour(f->path_colour);
    std::size_t first = 0;  // of the strip, in points
    for (std::size_t k = 0; k < f->path_strips; ++k) {
      const std::size_t n = f->path_strip_points[k];
      if (n >= 2 && first + n <= f->path_points) {
        glBegin(GL_LINE_STRIP);
        for (std::size_t i = first; i < first + n; ++i) glVertex3d(f->path_xyz[3 * i], f->path_xyz[3 * i + 1], f->path_xyz[3 * i + 2]);
        glEnd();
      }
      first += n;
    }
    glEnable(GL_LIGHTING);
  }
  glFinish();
  return true;
}

const SafeplanRenderModule kModule{kRenderModuleVersion, &create, &render, &destroy};

}  // namespace

extern "C" __attribute__((visibility("default"))) const SafeplanRenderModule* safeplan_render_module() { return &kModule; }
