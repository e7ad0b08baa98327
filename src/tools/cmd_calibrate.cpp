// `twinsight calibrate intrinsics|extrinsics`: the camera's intrinsics from board views
// (image files or a live V4L2 stream), written as the file camera.calibration_file reads,
// and its height, pitch and roll from one frame of the field (docs/calibration.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "twinsight/calib/extrinsics.hpp"
#include "twinsight/calib/intrinsics.hpp"
#include "twinsight/core/angle.hpp"

namespace twinsight::tools {
namespace {

struct IntrinsicsArgs {
  std::vector<std::string> images;
  std::string device;
  int frames = 20;
  std::string board = "9x6";
  double square_m = 0.06, marker_m = 0.045;
  int min_views = 6;
  double min_move_px = 40.0;
  std::string out, preview;
  bool allow_poor_coverage = false;
};

struct ExtrinsicsArgs {
  std::string image, calibration, overlay;
  calib::FieldModel field;
  std::vector<double> guess{0.0, 0.0, 0.0};  // x_m, y_m, yaw_deg
};

/// Grabs frames from a V4L2 device until `views` views are taken (the board found and
/// moved); returns the frames offered, the last one in `last`.
int collect_from_device(calib::ViewCollector& collector, const std::string& device, int views,
                        cv::Mat& last) {
  cv::VideoCapture cap(device, cv::CAP_V4L2);
  if (!cap.isOpened()) throw calib::CalibError(device + ": cannot open the V4L2 device");
  int offered = 0;
  while (static_cast<int>(collector.views().size()) < views) {
    if (!cap.read(last) || last.empty()) {
      throw calib::CalibError(device + ": no frame after " + std::to_string(offered) +
                              " frames (" + std::to_string(collector.views().size()) +
                              " views taken)");
    }
    const std::string name = "frame " + std::to_string(offered++);
    if (collector.offer(last, name) == calib::Offer::kTaken) {
      std::fprintf(stderr, "view %zu/%d taken (%s)\n", collector.views().size(), views,
                   name.c_str());
    }
  }
  return offered;
}

void print_coverage(const calib::Coverage& c) {
  std::printf("coverage (board corners per image cell, %dx%d):\n", c.grid_cols, c.grid_rows);
  for (int r = 0; r < c.grid_rows; ++r) {
    std::printf(" ");
    for (int col = 0; col < c.grid_cols; ++col) {
      std::printf(" %5d", c.counts[static_cast<std::size_t>(r * c.grid_cols + col)]);
    }
    std::printf("\n");
  }
  for (const std::string& m : c.missing) std::printf("coverage: no corner in the %s\n", m.c_str());
  const char* verdict = c.verdict == calib::CoverageVerdict::kGood   ? "good"
                        : c.verdict == calib::CoverageVerdict::kWarn ? "warn"
                                                                     : "FAIL";
  std::printf("coverage: %s (%d empty cells)\n", verdict, c.empty_cells);
}

void print_intrinsics(const calib::IntrinsicsResult& r, const calib::ViewCollector& c) {
  for (std::size_t i = 0; i < r.view_rms_px.size(); ++i) {
    std::printf("view %-40s rms_px %.4f\n", c.views()[i].name.c_str(), r.view_rms_px[i]);
  }
  const cv::Matx33d& k = r.calibration.camera_matrix;
  std::printf("views %zu rms_px %.4f\n", r.view_rms_px.size(), r.rms_px);
  std::printf("fx_px %.3f fy_px %.3f cx_px %.3f cy_px %.3f\n", k(0, 0), k(1, 1), k(0, 2),
              k(1, 2));
  std::printf("distortion (k1 k2 p1 p2 k3 k4 k5 k6)");
  for (int i = 0; i < 8; ++i) std::printf(" %.6g", r.calibration.distortion.at<double>(i));
  std::printf("\n");
}

int run_intrinsics(const IntrinsicsArgs& a) {
  if (a.images.empty() == a.device.empty()) {
    throw calib::CalibError("give either --images FILE... or --device /dev/videoN");
  }
  calib::ViewCollector collector(calib::BoardSpec::parse(a.board, a.square_m, a.marker_m),
                                 a.device.empty() ? 0.0 : a.min_move_px);
  cv::Mat last;
  int offered = static_cast<int>(a.images.size());
  if (a.device.empty()) {
    calib::offer_images(collector, a.images);
    last = cv::imread(a.images.back(), cv::IMREAD_COLOR);
  } else {
    offered = collect_from_device(collector, a.device, a.frames, last);
  }
  for (const std::string& name : collector.without_board()) {
    std::printf("no board: %s\n", name.c_str());
  }
  const calib::IntrinsicsResult r = calib::calibrate_views(collector, offered, a.min_views);
  print_intrinsics(r, collector);
  const calib::Coverage coverage = calib::check_coverage(collector.views(), collector.image_size());
  print_coverage(coverage);
  if (coverage.verdict == calib::CoverageVerdict::kFail && !a.allow_poor_coverage) {
    std::fprintf(stderr, "calibrate: the board never reached an edge of the image; take views "
                         "there (or --allow-poor-coverage); %s not written\n", a.out.c_str());
    return 2;
  }
  r.calibration.save(a.out);
  std::printf("wrote %s\n", a.out.c_str());
  if (!a.preview.empty()) {
    if (!cv::imwrite(a.preview, calib::undistorted_preview(last, r.calibration))) {
      throw calib::CalibError(a.preview + ": cannot write the preview PNG");
    }
    std::printf("wrote %s\n", a.preview.c_str());
  }
  return 0;
}

int run_extrinsics(const ExtrinsicsArgs& a) {
  const geometry::CameraCalibration calibration = geometry::CameraCalibration::load(a.calibration);
  const cv::Mat frame = cv::imread(a.image, cv::IMREAD_COLOR);
  if (frame.empty()) throw calib::CalibError(a.image + ": cannot read image");
  if (frame.cols != calibration.image_width_px || frame.rows != calibration.image_height_px) {
    throw calib::CalibError(a.image + ": image is " + std::to_string(frame.cols) + "x" +
                            std::to_string(frame.rows) + ", " + a.calibration + " is for " +
                            std::to_string(calibration.image_width_px) + "x" +
                            std::to_string(calibration.image_height_px));
  }
  calib::FieldCameraPose guess;
  guess.x_m = a.guess[0];
  guess.y_m = a.guess[1];
  guess.yaw_rad = deg_to_rad(a.guess[2]);
  const std::vector<cv::Point2f> points = calib::find_line_points(frame);
  const calib::ExtrinsicsResult r = calib::fit_extrinsics(points, calibration, a.field, guess);
  const calib::FieldCameraPose& p = r.pose;
  std::printf("height_m %.4f pitch_deg %.3f roll_deg %.3f\n", p.height_m, rad_to_deg(p.pitch_rad),
              rad_to_deg(p.roll_rad));
  std::printf("field pose x_m %.3f y_m %.3f yaw_deg %.2f\n", p.x_m, p.y_m, rad_to_deg(p.yaw_rad));
  std::printf("residual_px %.3f inliers %.1f %% of %d line points\n", r.residual_px,
              100.0 * r.inlier_fraction, r.line_pixels);
  std::printf("camera:\n  height_m: %.4f\n  pitch_rad: %.5f\n  roll_rad: %.5f\n", p.height_m,
              p.pitch_rad, p.roll_rad);
  if (!a.overlay.empty() &&
      !cv::imwrite(a.overlay, calib::draw_field_overlay(frame, calibration, a.field, p))) {
    throw calib::CalibError(a.overlay + ": cannot write the overlay PNG");
  }
  return 0;
}

void add_intrinsics(CLI::App& app, IntrinsicsArgs& a) {
  CLI::App* c = app.add_subcommand(
      "intrinsics", "OpenCV rational model from board views; writes the camera.calibration_file");
  c->add_option("--images", a.images, "board images (PNG, JPEG, ...)");
  c->add_option("--device", a.device, "live V4L2 device, e.g. /dev/video0");
  c->add_option("--frames", a.frames, "views to take from the device")->check(CLI::Range(1, 500));
  c->add_option("--board", a.board, "COLSxROWS inner corners, or charuco:COLSxROWS squares")
      ->capture_default_str();
  c->add_option("--square-m", a.square_m, "square side (m)")->capture_default_str();
  c->add_option("--marker-m", a.marker_m, "ChArUco marker side (m)")->capture_default_str();
  c->add_option("--min-views", a.min_views, "fewest views to calibrate from")
      ->check(CLI::Range(3, 1000))
      ->capture_default_str();
  c->add_option("--min-move-px", a.min_move_px, "device: mean corner motion for a new view")
      ->capture_default_str();
  c->add_option("--out", a.out, "calibration file to write (YAML)")->required();
  c->add_option("--preview", a.preview, "undistorted preview PNG of the last frame");
  c->add_flag("--allow-poor-coverage", a.allow_poor_coverage,
              "write the file even when the board never reached an image edge");
}

void add_extrinsics(CLI::App& app, ExtrinsicsArgs& a) {
  CLI::App* c = app.add_subcommand(
      "extrinsics", "camera height, pitch, roll (and field pose) from one frame of the field");
  c->add_option("--image", a.image, "a frame of the field")->required();
  c->add_option("--calibration", a.calibration, "the camera's intrinsics file")->required();
  c->add_option("--field-length-m", a.field.length_m, "between the goal lines")
      ->capture_default_str();
  c->add_option("--field-width-m", a.field.width_m, "between the touch lines")
      ->capture_default_str();
  c->add_option("--goal-area-depth-m", a.field.goal_area_depth_m)->capture_default_str();
  c->add_option("--goal-area-width-m", a.field.goal_area_width_m)->capture_default_str();
  c->add_option("--circle-radius-m", a.field.centre_circle_radius_m)->capture_default_str();
  c->add_option("--guess", a.guess, "rough field pose X_M,Y_M,YAW_DEG of the camera")
      ->expected(3)
      ->delimiter(',');
  c->add_option("--overlay", a.overlay, "PNG of the frame with the fitted field lines");
}

}  // namespace

int cmd_calibrate(int argc, char** argv) {
  CLI::App app{"Camera calibration: intrinsics from board views, extrinsics from a field "
               "frame (docs/calibration.md)",
               "twinsight calibrate"};
  app.require_subcommand(1);
  IntrinsicsArgs in;
  ExtrinsicsArgs ex;
  add_intrinsics(app, in);
  add_extrinsics(app, ex);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return app.got_subcommand("intrinsics") ? run_intrinsics(in) : run_extrinsics(ex);
  } catch (const calib::CalibError& e) {
    std::fprintf(stderr, "calibrate: %s\n", e.what());
  } catch (const geometry::CalibrationError& e) {
    std::fprintf(stderr, "calibrate: %s\n", e.what());
  }
  return 2;
}

}  // namespace twinsight::tools
