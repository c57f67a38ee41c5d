// scripts/bench motion: stylized motion frames of thesis Table 5.1's scale (ball 1200 triangles
// and 160 samples, rod 80 triangles and 100 samples, a 37k-triangle mesh and 60 samples; all
// 1280x720), and the memory of their TAOs including Embree's BVH.
// Prints "name: value" lines; timings are wall-clock seconds of one frame each.
#include "median_seconds.h"
#include "motion/adaptive_sampling.h"
#include "motion/motion_renderer.h"
#include "../core/motion/motion_test_meshes.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <string>
#include <memory>

using namespace impasto;
using impasto::bench::median_seconds;

namespace {

Camera camera_looking_down_z(double distance, int width, int height) {
  BlenderCameraParams p;
  p.world_from_camera = Mat4(1.0);
  p.world_from_camera[3] = Vec4(0, 0, distance, 1);
  p.resolution_x = width;
  p.resolution_y = height;
  p.clip_start = 0.1;
  p.clip_end = 1000.0;
  return Camera::from_blender(p);
}

SurfaceShader shader(const Vec3& color) {
  SurfaceShader s;
  s.base_color = color;
  s.ambient = Vec3(0.15);
  s.lights.push_back({true, glm::normalize(Vec3(0.4, 0.6, 1.0)), Vec3(0.9)});
  return s;
}

struct Scene {
  Camera camera;
  MotionObject object;
  MotionRenderSettings settings;
};

double cpu_seconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// FNV-1a of the frame's premultiplied RGBA floats: two builds that print the same value
// rendered the same pixels, bit for bit.
uint64_t pixel_hash(const ImageRGBA& image) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(image.data());
  uint64_t hash = 14695981039346656037ull;
  for (size_t i = 0; i < image.pixel_count() * sizeof(Vec4f); ++i)
    hash = (hash ^ bytes[i]) * 1099511628211ull;
  return hash;
}

// Wall-clock seconds of one frame (TAO scene build included); `cpu` gets the process CPU
// seconds it took (the machine is shared: wall time alone depends on the other load), `hash`
// the pixel_hash of the frame.
double render_seconds(const Scene& scene, double& mib, double& cpu, uint64_t& hash) {
  std::unique_ptr<MotionRenderer> renderer;
  const double cpu_start = cpu_seconds();
  const double seconds = median_seconds(1, [&] {
    renderer = std::make_unique<MotionRenderer>(scene.camera, std::vector<MotionObject>{scene.object},
                                                scene.settings);
    renderer->render();
  });
  cpu = cpu_seconds() - cpu_start;
  mib = double(renderer->memory_bytes()) / double(1 << 20);
  hash = pixel_hash(renderer->combined());
  return seconds;
}

double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The ray casts alone ("--rays"): the view ray through every pixel center of the frame, every
// TAO hit over the intervals the scene's effects read (the union of their time ranges), on one
// thread, in packets of 4x4 pixels as the renderer casts them (`single`: one ray at a
// time), each ray's hits sorted by distance (which the renderer leaves to
// build_trace_segments). Prints NAME_rays_cpu_s (or NAME_single_rays_cpu_s; thread CPU seconds, scene build
// excluded), NAME_hits and NAME_rays_tao_mib (the TAO and its Embree scenes); with
// `dump_path`, writes every hit (pixel index, then the TaoHit fields) in pixel order to that
// file so that two builds, or packets and single rays, can be compared hit for hit.
void intersect_only(const char* name, const Scene& scene, bool single, const std::string& dump_path) {
  const TimeAggregateObject& tao = *scene.object.tao;
  double begin = tao.time_end(), end = tao.time_begin();
  for (const MotionEffect& e : scene.object.effects) {
    const auto range = effect_time_range(e);
    begin = std::min(begin, range.first);
    end = std::max(end, range.second);
  }
  const int first = tao.interval_at(std::max(begin, tao.time_begin()));
  const int last = tao.interval_at(std::min(end, tao.time_end()));
  const TaoIntersector intersector(tao);
  std::FILE* dump = dump_path.empty() ? nullptr : std::fopen(dump_path.c_str(), "wb");
  const Camera& camera = scene.camera;
  // The hits of a row of blocks, those of pixel (x, y0 + k) at row_hits[k * width + x].
  constexpr int kBlockWidth = MotionRenderer::kBlockWidth;
  constexpr int kBlockHeight = MotionRenderer::kBlockHeight;
  std::vector<std::vector<TaoHit>> row_hits(kBlockHeight * size_t(camera.width()));
  long long hit_count = 0;
  const double start = thread_cpu_seconds();
  for (int y0 = 0; y0 < camera.height(); y0 += kBlockHeight) {
    const int rows = std::min(kBlockHeight, camera.height() - y0);
    for (int x0 = 0; x0 < camera.width(); x0 += kBlockWidth) {
      TaoRay rays[TaoIntersector::kPacketRays];
      std::vector<TaoHit>* hits[TaoIntersector::kPacketRays];
      int count = 0;
      for (int k = 0; k < rows; ++k)
        for (int x = x0; x < std::min(x0 + kBlockWidth, camera.width()); ++x) {
          const Vec2 pixel(x + 0.5, y0 + k + 0.5);
          const Vec3 origin = camera.unproject(pixel, 0.0);
          rays[count] = {origin, camera.unproject(pixel, 1.0) - origin, camera.clip_start(),
                         camera.clip_end(), first, last};
          hits[count] = &row_hits[size_t(k) * size_t(camera.width()) + size_t(x)];
          hits[count++]->clear();
        }
      if (single)
        for (int i = 0; i < count; ++i) intersector.intersect_packet(&rays[i], 1, &hits[i]);
      else
        intersector.intersect_packet(rays, count, hits);
    }
    for (int k = 0; k < rows; ++k)
      for (int x = 0; x < camera.width(); ++x) {
        const std::vector<TaoHit>& hits = row_hits[size_t(k) * size_t(camera.width()) + size_t(x)];
        hit_count += (long long)hits.size();
        if (dump)
          for (const TaoHit& h : hits) {
            const int index = (y0 + k) * camera.width() + x, on_patch = h.on_patch;
            std::fwrite(&index, sizeof index, 1, dump);
            std::fwrite(&on_patch, sizeof on_patch, 1, dump);
            std::fwrite(&h.step, sizeof h.step, 1, dump);
            std::fwrite(&h.primitive, sizeof h.primitive, 1, dump);
            const double values[4] = {h.distance, h.time, h.a, h.b};
            std::fwrite(values, sizeof values, 1, dump);
          }
      }
  }
  const double cpu = thread_cpu_seconds() - start;
  if (dump) std::fclose(dump);
  std::printf("%s_%srays_cpu_s: %.3f\n%s_hits: %lld\n", name, single ? "single_" : "", cpu, name,
              hit_count);
  const double mib = double(tao.memory_bytes() + intersector.embree_bytes()) / double(1 << 20);
  std::printf("%s_rays_tao_mib: %.2f\n", name, mib);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  const int width = 1280, height = 720;
  // Ball: 1200 triangles translating across the frame and spinning, speed lines from 24 seed
  // vertices plus an instant render at the current time.
  Scene ball{camera_looking_down_z(15.0, width, height), {}, {}};
  {
    const test::MeshData mesh = test::uv_sphere(21, 30, 1.0);
    ball.object.tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 160),
                                          [](const Vec3& p, double t) {
                                            return test::rotate_z(test::rotate_y(p, 6.0 * t), 2.0 * t) +
                                                   Vec3(-4.0 + 8.0 * t, 0.6 * std::sin(3.0 * t), 0.0);
                                          });
    ball.object.shader = shader({0.9, 0.4, 0.2});
    MotionEffect lines;
    lines.kind = MotionEffectKind::SpeedLines;
    lines.time = 0.8;
    lines.time_end = 0.8;
    for (int k = 0; k < 24; ++k) lines.seed_vertices.push_back(1 + (k * 37) % (int(mesh.vertices.size()) - 2));
    lines.line_width = 0.05;
    lines.line_length = 0.6;
    MotionEffect instant;
    instant.time = 0.8;
    ball.object.effects = {instant, lines};
  }
  // Rod: 80 triangles spinning about an axis near its lower end, blur plus a crisp instant.
  Scene rod{camera_looking_down_z(10.0, width, height), {}, {}};
  {
    rod.object.tao = test::spinning_rod(/*inside_out=*/true);
    rod.object.shader = shader({0.3, 0.5, 0.9});
    MotionEffect blur;
    blur.kind = MotionEffectKind::MotionBlur;
    blur.time_begin = 0.5;
    blur.time_end = 1.0;
    blur.weights = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};  // slightly ramped (Fig. 5.9 a)
    MotionEffect instant;
    instant.time = 1.0;
    rod.object.effects = {instant, blur};
  }
  // 37k triangles: a wobbling sphere moving diagonally, blur plus instant render.
  int mesh_width = width, mesh_height = height;
  // Arguments: "--quick" renders the 37k mesh at 640x360; names (ball, rod, mesh37k) pick scenes.
  // "--rays" times the ray casts alone instead of whole frames (intersect_only), "--single-rays"
  // the same cast one ray at a time, and "--dump-hits=PREFIX" writes their hits to
  // PREFIX_NAME.bin.
  bool quick = false, rays = false, single = false, run_ball = true, run_rod = true,
       run_mesh = true;
  std::string dump_prefix;
  if (argc > 1) run_ball = run_rod = run_mesh = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    quick |= a == "--quick";
    rays |= a == "--rays";
    if (a == "--single-rays") rays = single = true;
    if (a.rfind("--dump-hits=", 0) == 0) rays = true, dump_prefix = a.substr(12);
    run_ball |= a == "ball";
    run_rod |= a == "rod";
    run_mesh |= a == "mesh37k";
  }
  if ((quick || rays) && !run_ball && !run_rod && !run_mesh) run_ball = run_rod = run_mesh = true;
  if (quick) mesh_width = 640, mesh_height = 360;
  Scene mesh37k{camera_looking_down_z(15.0, mesh_width, mesh_height), {}, {}};
  {
    const test::MeshData mesh = test::uv_sphere(97, 192, 1.5);
    mesh37k.object.tao = test::sample_motion(mesh, uniform_sample_times(0.0, 1.0, 60),
                                             [](const Vec3& p, double t) {
                                               const double wobble = 1.0 + 0.08 * std::sin(5.0 * p.z + 8.0 * t);
                                               return test::rotate_z(p * wobble, 1.5 * t) +
                                                      Vec3(-3.0 + 6.0 * t, -1.0 + 2.0 * t, 0.0);
                                             });
    mesh37k.object.shader = shader({0.7, 0.7, 0.6});
    MotionEffect blur;
    blur.kind = MotionEffectKind::MotionBlur;
    blur.time_begin = 0.0;
    blur.time_end = 1.0;
    blur.weights = {1.0, 1.0};
    MotionEffect instant;
    instant.time = 1.0;
    mesh37k.object.effects = {instant, blur};
  }
  if (rays) {
    const auto dump = [&](const char* name) {
      return dump_prefix.empty() ? std::string() : dump_prefix + "_" + name + ".bin";
    };
    if (run_ball) intersect_only("ball", ball, single, dump("ball"));
    if (run_rod) intersect_only("rod", rod, single, dump("rod"));
    if (run_mesh) intersect_only("mesh37k", mesh37k, single, dump("mesh37k"));
    return 0;
  }
  double ball_mib = 0, rod_mib = 0, mesh_mib = 0, cpu = 0;
  uint64_t hash = 0;
  if (run_ball) {
  const double ball_s = render_seconds(ball, ball_mib, cpu, hash);
  std::printf("ball_triangles: %d\n", ball.object.tao->triangle_count());
  std::printf("ball_samples: %d\n", ball.object.tao->sample_count());
  std::printf("ball_s: %.3f\n", ball_s);
  std::printf("ball_cpu_s: %.3f\n", cpu);
  std::printf("ball_tao_mib: %.2f\n", ball_mib);
  std::printf("ball_pixel_hash: %016llx\n", (unsigned long long)hash);
  std::fflush(stdout);
  }
  if (run_rod) {
  const double rod_s = render_seconds(rod, rod_mib, cpu, hash);
  std::printf("rod_triangles: %d\n", rod.object.tao->triangle_count());
  std::printf("rod_s: %.3f\n", rod_s);
  std::printf("rod_cpu_s: %.3f\n", cpu);
  std::printf("rod_tao_mib: %.2f\n", rod_mib);
  std::printf("rod_pixel_hash: %016llx\n", (unsigned long long)hash);
  std::fflush(stdout);
  }
  if (run_mesh) {
  const double mesh_s = render_seconds(mesh37k, mesh_mib, cpu, hash);
  std::printf("mesh37k_triangles: %d\n", mesh37k.object.tao->triangle_count());
  std::printf("mesh37k_resolution: %dx%d\n", mesh_width, mesh_height);
  std::printf("mesh37k_s: %.3f\n", mesh_s);
  std::printf("mesh37k_cpu_s: %.3f\n", cpu);
  std::printf("mesh37k_tao_mib: %.2f\n", mesh_mib);
  std::printf("mesh37k_pixel_hash: %016llx\n", (unsigned long long)hash);
  }
  return 0;
}
