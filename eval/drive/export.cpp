#include "eval/drive/export.hpp"

#include <fmt/format.h>
#include <png.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include "eval/drive/fly.hpp"
#include "eval/drive/progress.hpp"
#include "eval/metrics/tum.hpp"
#include "sim/flight/flight.hpp"
#include "sim/payload/payload.hpp"
#include "sim/perturb/apply.hpp"
#include "sim/sensors/camera.hpp"
#include "sim/sensors/clock.hpp"
#include "sim/sensors/sync_board.hpp"
#include "sim/sensors/vlp32c.hpp"

namespace sylva::eval {
namespace {

namespace fs = std::filesystem;

template <class T>
void Put(std::string* out, const T& v) {
  out->append(reinterpret_cast<const char*>(&v), sizeof(T));
}

void Write(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

std::string KittiBin(const msgs::LidarScan& s) {
  std::string b;
  b.reserve(s.points.size() * 16);
  for (const auto& p : s.points) {
    Put(&b, p.x), Put(&b, p.y), Put(&b, p.z), Put(&b, p.intensity / 255.0f);
  }
  return b;
}

std::string Pcd(const msgs::LidarScan& s) {
  std::string b = fmt::format(
      "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity ring time\n"
      "SIZE 4 4 4 4 2 4\nTYPE F F F F U F\nCOUNT 1 1 1 1 1 1\nWIDTH {0}\nHEIGHT 1\nVIEWPOINT 0 0 0 "
      "1 0 0 0\n"
      "POINTS {0}\nDATA binary\n",
      s.points.size());
  for (const auto& p : s.points) {
    Put(&b, p.x), Put(&b, p.y), Put(&b, p.z), Put(&b, p.intensity), Put(&b, p.ring),
        Put(&b, p.time_offset_s);
  }
  return b;
}

std::string Labels(const sim::LidarFrame& f) {
  std::string b;
  for (const auto& t : f.truth) {
    Put(&b, t.object_id), Put(&b, static_cast<std::uint8_t>(t.cls)), Put(&b, t.true_range_m);
  }
  return b;
}

// Every instance id the Truth files use: the terrain (0), the forest's objects and the dynamic
// agents (ids from sim::kAgentIdBase, class `other`), with their class (as lidar_labels and
// image_2_classes store it), kind and tree.
std::string InstancesCsv(const scenes::Forest& forest,
                         const std::vector<sim::Perturbation>& perturb) {
  std::string csv = "id,class,class_id,kind,tree\n";
  const auto row = [&](std::uint32_t id, scenes::SemanticClass cls, const std::string& kind,
                       int tree) {
    csv += fmt::format("{},{},{},{},{}\n", id, scenes::ClassName(cls), static_cast<int>(cls), kind,
                       tree);
  };
  row(0, scenes::SemanticClass::kGround, "terrain", -1);
  for (const scenes::Object& o : forest.objects) row(o.id, o.cls, o.kind, o.tree);
  for (std::uint32_t id : sim::AgentIds(perturb))
    row(id, scenes::SemanticClass::kOther, "agent", -1);
  return csv;
}

// The class of each pixel of a Truth frame (one byte each, row-major): scenes::SemanticClass by
// the pixel's instance, 255 for the sky. `class_of`: class by instance id (the forest's).
std::string ClassImage(const std::vector<std::uint32_t>& instance,
                       const std::vector<std::uint8_t>& class_of) {
  constexpr char kSky = static_cast<char>(255);
  std::string b(instance.size(), kSky);
  for (std::size_t i = 0; i < instance.size(); ++i) {
    const std::uint32_t id = instance[i];
    if (id == sim::kSkyId) continue;
    if (id >= sim::kAgentIdBase) {
      b[i] = static_cast<char>(scenes::SemanticClass::kOther);
    } else if (id < class_of.size()) {
      b[i] = static_cast<char>(class_of[id]);
    }
  }
  return b;
}

std::string Matrix34(const Eigen::Isometry3d& T) {
  std::string s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) s += fmt::format("{}{:.9g}", (r || c) ? " " : "", T.matrix()(r, c));
  return s;
}

// A pose as a YAML flow list of its 16 row-major matrix entries.
std::string Matrix44Yaml(const Eigen::Isometry3d& T) {
  std::string s = "[";
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      s += fmt::format("{}{:.9g}", (r || c) ? ", " : "", T.matrix()(r, c));
  return s + "]";
}

std::string CalibYaml(const Scenario& s) {
  const Eigen::Isometry3d& T = s.sensors.lidar.T_body_lidar;
  std::string y = "# Extrinsics are T_body_sensor (sensor frame in the body = IMU frame).\n";
  y += "T_body_lidar: " + Matrix44Yaml(T) + "  # row-major 4 x 4\n";
  y += fmt::format(
      "lidar:\n  model: VLP-32C\n  rotation_hz: {}\n  beams:  # laser id: [elevation_deg, "
      "azimuth_offset_deg]\n",
      s.sensors.lidar.rotation_hz);
  for (int i = 0; i < sim::kVlp32cLasers; ++i) {
    y += fmt::format("    - [{}, {}]\n", sim::Vlp32cBeams()[i].elevation_deg,
                     sim::Vlp32cBeams()[i].azimuth_offset_deg);
  }
  y += fmt::format(
      "imu:\n  rate_hz: {}\n  accelerometer_noise_density: {}\n  accelerometer_random_walk: {}\n"
      "  gyroscope_noise_density: {}\n  gyroscope_random_walk: {}\n",
      s.sensors.imu.rate_hz, s.sensors.imu.accel.noise_density, s.sensors.imu.accel.random_walk,
      s.sensors.imu.gyro.noise_density, s.sensors.imu.gyro.random_walk);
  if (s.sensors.cameras.enabled) {
    // Intrinsics in pixels; distortion is OpenCV's radial-tangential [k1, k2, p1, p2, k3].
    const sim::CamerasConfig& c = s.sensors.cameras;
    const sim::CameraMounts m = sim::PayloadCameraMounts(c);
    y += "cameras:\n";
    const auto camera = [&](const char* name, const sim::CameraConfig& config,
                            const Eigen::Isometry3d& T, double rate_hz, const char* folder) {
      const msgs::CameraIntrinsics k = sim::Intrinsics(config);
      y += fmt::format("  {}:\n    folder: {}\n    rate_hz: {}\n    T_body_camera: {}\n", name,
                       folder, rate_hz, Matrix44Yaml(T));
      y +=
          fmt::format("    resolution: [{}, {}]\n    intrinsics: [{}, {}, {}, {}]  # fx fy cx cy\n",
                      k.width, k.height, k.fx, k.fy, k.cx, k.cy);
      y += fmt::format("    distortion: [{}, {}, {}, {}, {}]\n", k.distortion[0], k.distortion[1],
                       k.distortion[2], k.distortion[3], k.distortion[4]);
    };
    camera("left", c.stereo, m.left, c.stereo_rate_hz, "image_2");
    camera("right", c.stereo, m.right, c.stereo_rate_hz, "image_3");
    camera("multispectral", c.multispectral, m.multispectral, c.multispectral_rate_hz, "nir");
  }
  return y;
}

// 8-bit RGB (top row first) as PNG, through cairo's xRGB surfaces.
// An 8-bit RGB PNG at zlib's fastest setting (Huffman coding of the Sub filter's differences): a
// camera image with sensor noise hardly compresses anyway, and libpng's default (adaptive filters,
// level 6) costs more than rendering it.
void WritePng(const fs::path& path, int w, int h, const std::vector<std::uint8_t>& rgb) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) throw std::runtime_error("cannot write " + path.string());
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  bool ok = png && info;
  if (ok && setjmp(png_jmpbuf(png))) ok = false;  // libpng reports errors by longjmp
  if (ok) {
    png_init_io(png, file);
    png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), 8,
                 PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 1);
    png_set_compression_strategy(png,
                                 2);  // Z_HUFFMAN_ONLY: no string matching (noise has none to find)
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_write_info(png, info);
    for (int y = 0; y < h; ++y) png_write_row(png, &rgb[3 * static_cast<std::size_t>(y) * w]);
    png_write_end(png, nullptr);
  }
  png_destroy_write_struct(png ? &png : nullptr, info ? &info : nullptr);
  const bool closed = std::fclose(file) == 0;
  if (!ok || !closed) throw std::runtime_error("cannot write " + path.string());
}

template <class T>
std::string Raw(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

// Stereo (image_2 left, image_3 right, with Truth depth, instances and classes of the left camera)
// and multispectral (nir: R, G, NIR) images, stamped by the Jetson's clock. Images are rendered
// and written by `threads` renderers (one EGL context each), each taking the next shot; every
// image's noise has its own seed and its file name comes from the shot, so the files do not
// depend on the thread count.
long ExportCameras(sim::Payload* payload, const sim::World& world, const fs::path& dir,
                   std::FILE* log_out, int threads) {
  for (const char* sub :
       {"image_2", "image_3", "image_2_depth", "image_2_instances", "image_2_classes", "nir"}) {
    fs::create_directories(dir / sub);
  }
  std::vector<std::uint8_t> class_of(
      1, static_cast<std::uint8_t>(scenes::SemanticClass::kGround));  // by instance id
  for (const scenes::Object& o : world.forest().objects) {
    if (o.id >= class_of.size()) class_of.resize(o.id + 1, 255);
    class_of[o.id] = static_cast<std::uint8_t>(o.cls);
  }
  using Camera = sim::CameraShot::Camera;
  const std::vector<sim::CameraShot>& shots = payload->CameraShots();
  std::string times_cam, times_nir;
  for (const sim::CameraShot& shot : shots) {
    if (shot.camera == Camera::kMultispectral)
      times_nir += fmt::format("{:.9f}\n", msgs::NsToSeconds(shot.stamp_ns));
    if (shot.camera == Camera::kRight)
      times_cam += fmt::format("{:.9f}\n", msgs::NsToSeconds(shot.stamp_ns));
  }
  threads = std::max(1, std::min<int>(threads, static_cast<int>(shots.size())));
  std::vector<std::unique_ptr<sim::CameraRenderer>> renderers(threads);
  // Each renderer renders a shot and writes its files (PNG encoding runs in parallel too).
  auto write = [&](const sim::CameraShot& shot, const sim::CameraFrame& f) {
    const std::string stem = fmt::format("{:06d}", shot.file);
    if (shot.camera == Camera::kLeft) {
      WritePng(dir / "image_2" / (stem + ".png"), f.width, f.height, f.rgb);
      Write(dir / "image_2_depth" / (stem + ".bin"), Raw(f.depth_m));
      Write(dir / "image_2_instances" / (stem + ".bin"), Raw(f.instance));
      Write(dir / "image_2_classes" / (stem + ".bin"), ClassImage(f.instance, class_of));
    } else {
      WritePng(dir / (shot.camera == Camera::kRight ? "image_3" : "nir") / (stem + ".png"), f.width,
               f.height, f.rgb);
    }
  };
  Progress bar("cameras", log_out);
  std::atomic<std::size_t> next{0}, done{0};
  std::string error;
  std::mutex error_mutex;
  auto work = [&](int thread) {
    try {
      if (!renderers[thread])
        renderers[thread] = std::make_unique<sim::CameraRenderer>(world, thread, threads);
      for (std::size_t k; (k = next++) < shots.size();) {
        write(shots[k], payload->Render(shots[k], renderers[thread].get()));
        const std::size_t n = ++done;
        if (thread == 0)
          bar.Update(static_cast<double>(n) / shots.size(),
                     fmt::format("image {}/{}", n, shots.size()));
      }
      renderers[thread]->Release();
    } catch (const std::exception& e) {
      if (renderers[thread]) renderers[thread]->Release();
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (error.empty()) error = e.what();
      next = shots.size();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  if (!error.empty()) throw std::runtime_error(error);
  bar.Done();
  Write(dir / "times_cam.txt", times_cam);
  Write(dir / "times_nir.txt", times_nir);
  return static_cast<long>(shots.size());
}

// KITTI-style calib.txt: P2/P3 project into the left/right images (rectified pair, left camera
// frame), Tr takes LiDAR points into the body (IMU) frame.
std::string CalibTxt(const Scenario& s) {
  const msgs::CameraIntrinsics k = sim::Intrinsics(s.sensors.cameras.stereo);
  const double b = s.sensors.cameras.baseline_m;
  const std::string p2 = fmt::format("{} 0 {} 0 0 {} {} 0 0 0 1 0", k.fx, k.cx, k.fy, k.cy);
  const std::string p3 =
      fmt::format("{} 0 {} {} 0 {} {} 0 0 0 1 0", k.fx, k.cx, -k.fx * b, k.fy, k.cy);
  return "P2: " + p2 + "\nP3: " + p3 + "\nTr: " + Matrix34(s.sensors.lidar.T_body_lidar) + "\n";
}

// velodyne/, velodyne_pcd/, lidar_labels/ and times.txt, scans made in chunks on `threads`
// threads and written in order; the numbers of scans and points into `sum`.
void ExportLidar(sim::Payload* payload, const fs::path& dir, std::FILE* log_out, int threads,
                 ExportSummary* sum) {
  const int scans = payload->scan_count();
  std::ofstream times(dir / "times.txt");
  Progress bar("lidar", log_out);
  const int chunk = 4 * threads;
  int written = 0;
  for (int first = 0; first < scans; first += chunk) {
    for (const sim::PayloadScan& p : payload->Scans(first, chunk, threads)) {
      if (p.dropped) continue;  // the sensor was silent: no scan
      const sim::LidarFrame& f = p.frame;
      const std::string stem = fmt::format("{:06d}", written++);
      Write(dir / "velodyne" / (stem + ".bin"), KittiBin(f.scan));
      Write(dir / "velodyne_pcd" / (stem + ".pcd"), Pcd(f.scan));
      Write(dir / "lidar_labels" / (stem + ".bin"), Labels(f));
      times << fmt::format("{:.9f}\n", msgs::NsToSeconds(f.scan.stamp_ns));
      sum->points += static_cast<long>(f.scan.points.size());
    }
    bar.Update(static_cast<double>(std::min(first + chunk, scans)) / scans,
               fmt::format("scan {}/{}", std::min(first + chunk, scans), scans));
  }
  bar.Done();
  sum->scans = written;
}

// imu.csv: the IMU's samples as sent. Returns their number.
long ExportImu(sim::Payload* payload, const fs::path& dir) {
  const std::vector<msgs::ImuSample> imu = payload->Imu();
  std::string csv = "t_ns,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps\n";
  for (const auto& m : imu) {
    csv += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", m.stamp_ns,
                       m.accel_mps2.x(), m.accel_mps2.y(), m.accel_mps2.z(), m.gyro_radps.x(),
                       m.gyro_radps.y(), m.gyro_radps.z());
  }
  Write(dir / "imu.csv", csv);
  return static_cast<long>(imu.size());
}

// gnss.nmea, gnss.csv, pps.csv and sync_nmea.csv: the receiver, its PPS and the sync board, as
// each computer stamped them. Returns the number of fixes.
long ExportGnssAndTime(sim::Payload* payload, const fs::path& dir) {
  std::string nmea,
      fixes = "t_ns,lat_deg,lon_deg,alt_m,quality,satellites,hdop,sigma_e_m,sigma_n_m,sigma_u_m\n";
  for (const auto& f : payload->GnssFixes()) {
    nmea += f.nmea;
    fixes += fmt::format("{},{:.9f},{:.9f},{:.4f},{},{},{:.2f},{:.3f},{:.3f},{:.3f}\n", f.stamp_ns,
                         f.latitude_deg, f.longitude_deg, f.altitude_m, f.quality, f.satellites,
                         f.hdop, f.sigma_enu_m.x(), f.sigma_enu_m.y(), f.sigma_enu_m.z());
  }
  std::string pps = "true_ns,nuc_ns,jetson_ns\n";  // the PPS edge as each computer latched it
  for (const sim::PpsStamp& e : payload->Pps())
    pps += fmt::format("{},{},{}\n", e.true_ns, e.nuc_ns, e.jetson_ns);
  Write(dir / "gnss.nmea", nmea);
  Write(dir / "gnss.csv", fixes);
  Write(dir / "pps.csv", pps);
  // The sync board's RMC after each edge, as each computer's serial port stamped its last byte.
  std::string sync = "pps_true_ns,received_true_ns,nuc_ns,jetson_ns,sentence\n";
  for (const sim::SyncStamp& m : payload->SyncNmea()) {
    const std::string& sentence = m.message.sentence;
    const std::string line = sentence.substr(0, sentence.find_last_not_of("\r\n") + 1);
    sync += fmt::format("{},{},{},{},\"{}\"\n", m.message.pps_true_ns, m.message.received_ns,
                        m.nuc_ns, m.jetson_ns, line);
  }
  Write(dir / "sync_nmea.csv", sync);
  return static_cast<long>(payload->Gnss().fixes.size());
}

}  // namespace

ExportSummary ExportDataset(const Scenario& s, const std::string& out_dir, std::FILE* log_out,
                            int threads) {
  const auto wall0 = std::chrono::steady_clock::now();
  const fs::path dir(out_dir);
  for (const char* sub : {"velodyne", "velodyne_pcd", "lidar_labels"})
    fs::create_directories(dir / sub);
  Write(dir / "scenario.yaml", ScenarioToYaml(s));

  if (log_out)
    std::fprintf(log_out, "export: forest, world and flight for '%s'...\n", s.name.c_str());
  // MuJoCo's forest model is for the cameras only.
  FlightStages stages;
  stages.after_stage = [&](const std::string& stage, double, const scenes::Forest& forest,
                           const FlownScenario&) {
    if (stage == "world") Write(dir / "instances.csv", InstancesCsv(forest, s.perturb));
  };
  const FlownScenario flown = FlyScenario(s, s.sensors.cameras.enabled, stages);
  const sim::Trajectory& truth = flown.flight.truth;

  ExportSummary sum;
  sum.flight_seconds = flown.flight.stats.sim_seconds;
  WriteTum(TruthPoses(truth, GtStride(s)), (dir / "gt.tum").string());
  Write(dir / "calib.yaml", CalibYaml(s));
  Write(dir / "calib.txt", CalibTxt(s));

  // The streams in this order: the Jetson's clock stamps the PPS, the sync board, then the cameras.
  threads = std::max(1, threads);
  sim::Payload payload(s.sensors, s.perturb, s.seed, *flown.world, truth);
  ExportLidar(&payload, dir, log_out, threads, &sum);
  sum.imu_samples = ExportImu(&payload, dir);
  sum.gnss_fixes = ExportGnssAndTime(&payload, dir);
  if (s.sensors.cameras.enabled)
    sum.camera_frames = ExportCameras(&payload, *flown.world, dir, log_out, threads);
  sum.perturbations = payload.stats();
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return sum;
}

}  // namespace sylva::eval
