// Contact sheet: poses from FK seen from in front of the dancer (turned 20 degrees for depth),
// orthographic, one scale for every panel so poses compare, each centred on its own root so a
// travelling dance stays in frame. Bones are drawn far to near, the far ones paler.
#include "preview/contact_sheet.h"

#include <cairo.h>
#include <fontconfig/fontconfig.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/error.h"
#include "core/motion/forward_kinematics.h"
#include "storage/file_util.h"
#include "storage/joint_side.h"

namespace choreo::storage {
namespace {

constexpr int kMaxColumns = 8;
constexpr double kTitleHeight = 30;
constexpr double kLabelHeight = 22;
constexpr double kMargin = 10;
constexpr double kViewTurn = 20.0 * 3.14159265358979323846 / 180.0;
constexpr double kHeadRadius = 0.1;  // metres
constexpr double kHeadLift = 0.09;   // head centre beyond the head joint, metres

struct Rgb {
  double r, g, b;
};
constexpr Rgb kLeft{74 / 255.0, 144 / 255.0, 226 / 255.0};
constexpr Rgb kRight{230 / 255.0, 140 / 255.0, 20 / 255.0};
constexpr Rgb kCentre{70 / 255.0, 78 / 255.0, 92 / 255.0};

Rgb SideColour(int joint) {
  const int side = JointSide(joint);
  return side > 0 ? kLeft : (side < 0 ? kRight : kCentre);
}

// A pose in the sheet's view: u right, v up from the floor, d depth (larger is farther), metres.
struct ViewPose {
  std::array<double, motion::kJointCount> u, v, d;
  double head_u, head_v;
};

struct View {
  Eigen::Vector3d right, toward;  // viewer's right and the direction from the dancer to the viewer
  double floor_y;
};

View MakeView(const motion::JointPositions& joints, int frame, double floor_y) {
  const Eigen::Vector3d hips =
      joints.At(frame, motion::kLeftHip) - joints.At(frame, motion::kRightHip);
  Eigen::Vector3d forward(-hips.z(), 0.0, hips.x());  // (left hip - right hip) x up
  if (forward.norm() < 1e-9) forward = Eigen::Vector3d::UnitZ();
  forward.normalize();
  const Eigen::Vector3d toward = Eigen::AngleAxisd(kViewTurn, Eigen::Vector3d::UnitY()) * forward;
  View view;
  view.toward = toward;
  view.right = Eigen::Vector3d(toward.z(), 0.0, -toward.x());  // up x toward
  view.floor_y = floor_y;
  return view;
}

ViewPose Project(const motion::JointPositions& joints, int frame, const View& view) {
  ViewPose pose;
  const Eigen::Vector3d root = joints.At(frame, motion::kRoot);
  for (int j = 0; j < motion::kJointCount; ++j) {
    const Eigen::Vector3d p = joints.At(frame, j) - root;
    pose.u[j] = p.dot(view.right);
    pose.v[j] = joints.At(frame, j).y() - view.floor_y;
    pose.d[j] = -p.dot(view.toward);
  }
  const int head = motion::kHead, neck = motion::JointParents()[motion::kHead];
  double du = pose.u[head] - pose.u[neck], dv = pose.v[head] - pose.v[neck];
  const double len = std::hypot(du, dv);
  if (len > 1e-9) du /= len, dv /= len;
  pose.head_u = pose.u[head] + kHeadLift * du;
  pose.head_v = pose.v[head] + kHeadLift * dv;
  return pose;
}

Rgb Mix(Rgb c, double toward_white) {
  return {c.r + (1 - c.r) * toward_white, c.g + (1 - c.g) * toward_white,
          c.b + (1 - c.b) * toward_white};
}

cairo_status_t AppendPng(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

std::string FormatSeconds(double seconds) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.2f s", seconds);
  return text;
}

}  // namespace

std::string RenderContactSheetPng(const motion::Motion& motion, const ContactSheetOptions& options,
                                  const std::string& motion_name, ContactSheetSummary* summary) {
  Require(options.poses >= 1, ErrorKind::kUsage, "--frames must be at least 1");
  Require(options.every >= 0, ErrorKind::kUsage, "--every must be positive");
  Require(options.columns >= 0, ErrorKind::kUsage, "columns must be positive");
  Require(options.panel_width >= 60 && options.panel_width <= 2000 && options.panel_height >= 80 &&
              options.panel_height <= 2000,
          ErrorKind::kUsage, "panel size must be 60..2000 x 80..2000 pixels");
  motion.Validate(motion_name);
  const int frames = motion.FrameCount();
  Require(frames >= 1, ErrorKind::kInvalidInput, motion_name + ": the motion has no frames");
  Require(options.first_frame >= 0 && options.first_frame < frames, ErrorKind::kUsage,
          "first frame " + std::to_string(options.first_frame) + " is outside " + motion_name +
              "'s " + std::to_string(frames) + " frames");

  // Which frames: `every` apart from `first_frame`, as many as fit.
  const int span = frames - 1 - options.first_frame;
  int count = std::min(options.poses, span + 1);
  int every = options.every;
  if (every == 0) every = count > 1 ? std::max(1, span / (count - 1)) : 1;
  count = std::min(count, span / every + 1);
  ContactSheetSummary out;
  out.every = every;
  for (int i = 0; i < count; ++i) out.frames.push_back(options.first_frame + i * every);

  // FK of the chosen frames only: panel i is frame i of `joints`.
  motion::JointPositions joints;
  joints.frames = count;
  joints.xyz.resize(std::size_t(count) * motion::kJointCount * 3);
  for (int i = 0; i < count; ++i) {
    const int f = out.frames[i];
    motion::ForwardKinematicsPose(motion.root_positions[f], &motion.Rotation(f, 0),
                                  joints.Frame(i));
  }
  double floor_y = joints.Frame(0)[1];
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < motion::kJointCount; ++j) floor_y = std::min(floor_y, joints.At(i, j).y());
  }
  floor_y -= 0.03;
  const View view = MakeView(joints, 0, floor_y);
  std::vector<ViewPose> poses;
  double max_v = 0.5, max_u = 0.3;
  for (int i = 0; i < count; ++i) {
    poses.push_back(Project(joints, i, view));
    const ViewPose& p = poses.back();
    for (int j = 0; j < motion::kJointCount; ++j) {
      max_u = std::max(max_u, std::abs(p.u[j]));
      max_v = std::max(max_v, p.v[j]);
    }
    max_u = std::max(max_u, std::abs(p.head_u) + kHeadRadius);
    max_v = std::max(max_v, p.head_v + kHeadRadius);
  }

  const int columns =
      options.columns > 0 ? std::min(options.columns, count) : std::min(count, kMaxColumns);
  const int rows = (count + columns - 1) / columns;
  const double pw = options.panel_width, ph = options.panel_height;
  const double top = options.title.empty() ? 0.0 : kTitleHeight;
  out.width = static_cast<int>(columns * pw);
  out.height = static_cast<int>(top + rows * ph);
  const double figure_h = ph - kLabelHeight - 2 * kMargin;
  const double scale = std::min(figure_h / max_v, (pw / 2 - kMargin) / max_u);

  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, out.width, out.height), cairo_surface_destroy);
  Require(cairo_surface_status(surface.get()) == CAIRO_STATUS_SUCCESS, ErrorKind::kInternal,
          "cairo: cannot create a " + std::to_string(out.width) + "x" + std::to_string(out.height) +
              " image");
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> owner(cairo_create(surface.get()),
                                                           cairo_destroy);
  cairo_t* cr = owner.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  if (!options.title.empty()) {
    cairo_set_source_rgb(cr, 0.15, 0.17, 0.2);
    cairo_set_font_size(cr, 14);
    cairo_move_to(cr, kMargin, kTitleHeight * 0.68);
    cairo_show_text(cr, options.title.c_str());
  }

  const double bone_width = std::clamp(scale * 0.03, 1.5, 8.0);
  const auto& parents = motion::JointParents();
  for (int i = 0; i < count; ++i) {
    const ViewPose& p = poses[i];
    const double x0 = (i % columns) * pw, y0 = top + (i / columns) * ph;
    const double cx = x0 + pw / 2, floor = y0 + kMargin + figure_h;
    auto X = [&](double u) { return cx + u * scale; };
    auto Y = [&](double v) { return floor - v * scale; };

    cairo_set_source_rgb(cr, 0.97, 0.975, 0.98);  // panel
    cairo_rectangle(cr, x0 + 2, y0 + 2, pw - 4, ph - 4);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.8, 0.82, 0.85);  // floor line
    cairo_set_line_width(cr, 1);
    cairo_move_to(cr, x0 + kMargin, floor + 0.5);
    cairo_line_to(cr, x0 + pw - kMargin, floor + 0.5);
    cairo_stroke(cr);
    cairo_save(cr);  // shadow under the root
    cairo_translate(cr, X(0), floor);
    cairo_scale(cr, 0.28 * scale, 0.05 * scale);
    cairo_arc(cr, 0, 0, 1, 0, 2 * 3.14159265358979323846);
    cairo_restore(cr);
    cairo_set_source_rgba(cr, 0, 0, 0, 0.1);
    cairo_fill(cr);

    // Bones far to near; the farthest are mixed 45% towards white.
    std::array<int, motion::kJointCount - 1> order;
    for (int j = 1; j < motion::kJointCount; ++j) order[j - 1] = j;
    auto depth = [&](int j) { return p.d[j] + p.d[parents[j]]; };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return depth(a) > depth(b); });
    const double near_d = depth(order.back()), far_d = depth(order.front());
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_width(cr, bone_width);
    for (int j : order) {
      const double fade = far_d > near_d ? 0.45 * (depth(j) - near_d) / (far_d - near_d) : 0.0;
      const Rgb c = Mix(SideColour(j), fade);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_move_to(cr, X(p.u[parents[j]]), Y(p.v[parents[j]]));
      cairo_line_to(cr, X(p.u[j]), Y(p.v[j]));
      cairo_stroke(cr);
    }
    for (int j = 0; j < motion::kJointCount; ++j) {
      const Rgb c = SideColour(j);
      cairo_set_source_rgb(cr, c.r * 0.7, c.g * 0.7, c.b * 0.7);
      cairo_arc(cr, X(p.u[j]), Y(p.v[j]), bone_width * 0.75, 0, 2 * 3.14159265358979323846);
      cairo_fill(cr);
    }
    cairo_set_source_rgb(cr, kCentre.r, kCentre.g, kCentre.b);
    cairo_arc(cr, X(p.head_u), Y(p.head_v), kHeadRadius * scale, 0, 2 * 3.14159265358979323846);
    cairo_fill(cr);

    const std::string label = FormatSeconds(out.frames[i] / motion.fps) + "  (frame " +
                              std::to_string(out.frames[i]) + ")";
    cairo_set_source_rgb(cr, 0.25, 0.27, 0.3);
    cairo_set_font_size(cr, 12);
    cairo_text_extents_t extents;
    cairo_text_extents(cr, label.c_str(), &extents);
    cairo_move_to(cr, cx - extents.width / 2 - extents.x_bearing, y0 + ph - kLabelHeight * 0.45);
    cairo_show_text(cr, label.c_str());
  }
  cairo_surface_flush(surface.get());

  std::string png;
  Require(cairo_surface_write_to_png_stream(surface.get(), AppendPng, &png) == CAIRO_STATUS_SUCCESS,
          ErrorKind::kInternal, "cairo: PNG encoding failed");
  if (summary) *summary = out;
  return png;
}

ContactSheetSummary WriteContactSheet(const std::string& path, const motion::Motion& motion,
                                      const ContactSheetOptions& options,
                                      const std::string& motion_name) {
  ContactSheetSummary summary;
  const std::string png = RenderContactSheetPng(motion, options, motion_name, &summary);
  WriteFileAtomically(path, png);
  return summary;
}

void ReleaseContactSheetCaches() {
  cairo_debug_reset_static_data();
  FcFini();
}

}  // namespace choreo::storage
