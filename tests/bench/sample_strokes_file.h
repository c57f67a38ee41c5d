#pragma once
// A painting exported from Blender for the C++ benchmarks: the exact inputs of the IMPASTO
// engine's FrameRenderer (gathered world-space strokes, brushes, canvas texture, render
// settings) and the cameras of some views. tests/bench/export_sample_strokes.py writes it
// for the default sample (samples/painted_head.py); tests/bench/sample_strokes_file.py is the
// same format in Python.
//
// The file is a list of named arrays, little-endian:
//   magic "IMPSTRK1" (8 bytes), uint32 entry count, then per entry
//   uint32 name length, name (UTF-8), uint8 type code ('f' float32, 'd' float64, 'i' int32,
//   'u' uint32, 's' UTF-8 string as bytes), uint8 dimension count n, n x uint64 extents,
//   the values in C order (row-major); nothing after the last entry.
// Entries (P points, S strokes, B brushes; scalars have no dimensions):
//   strokes.<field>          every field of Strokes: position (P,3) f, world_radius (P) f,
//                            pressure (P) f, reference_screen (P,2) f, stroke_start (S+1) i,
//                            color (S,3) f, width_px, spacing, flow (S) f, stroke_number (S) i,
//                            seed (S) u, brush (S) i, pressure_width, pressure_flow,
//                            jitter_rotation, jitter_flow, jitter_width, opacity (S) f
//   brush_count i; brush.<k>.alpha (H,W) f, row 0 at the bottom, for k in [0, B)
//   canvas_texture.alpha (H,W) f and canvas_texture.tile_px d (both or neither)
//   settings.method s ("DEPTH_OFFSET", "MIXED_ORDER", "DEPTH_ONLY"),
//   settings.depth_offset_per_stroke, .paint_order_window, .paint_order_window_growth,
//   .smoothing, .fragment_memory_budget (bytes) d; settings.tile_size i;
//   settings.background (4) f, premultiplied RGBA
//   views s: the view names, one per line; per view N: view.N.world_from_camera (4,4) d
//   (row-major), view.N.perspective i (0 or 1), view.N.lens_mm, .ortho_scale,
//   .sensor_width_mm, .sensor_height_mm, .shift_x, .shift_y, .clip_start, .clip_end,
//   .pixel_aspect_x, .pixel_aspect_y d; view.N.sensor_fit s; view.N.resolution_x,
//   .resolution_y i — the fields of BlenderCameraParams.
#include "base/camera.h"
#include "base/image.h"
#include "render/frame_renderer.h"
#include "stroke/brush.h"
#include "stroke/canvas_texture.h"
#include "stroke/strokes.h"

#include <optional>
#include <string>
#include <vector>

namespace impasto::bench {

struct SampleView {
  std::string name;
  BlenderCameraParams params;
};

struct SamplePainting {
  Strokes strokes;
  std::vector<ImageFloat> brush_alphas;       // level-0 alpha of each brush, in [0, 1]
  std::optional<ImageFloat> canvas_alpha;     // the canvas texture's alpha, when it is on
  double canvas_tile_px = 0.0;                // its tile size, reference-screen pixels
  RenderSettings settings;                    // method, c, d, b, gamma, budget, tiles, background
  std::vector<SampleView> views;

  // Brush::from_alpha of every brush alpha.
  std::vector<Brush> brushes() const;
  // CanvasTexture::from_alpha of the canvas alpha, or nothing when it is off.
  std::optional<CanvasTexture> canvas_texture() const;
  // The camera of the view named `name`; throws std::invalid_argument listing the views when
  // there is none.
  Camera camera(const std::string& name) const;
};

// Reads a sample strokes file. Throws std::runtime_error naming the path when the file cannot
// be opened, is not a sample strokes file (magic), is truncated, has bytes after its last
// entry, lacks an entry or holds one of the wrong type or shape, or when its strokes or views
// are invalid (validate_strokes, Camera::from_blender, parse_composite_method).
SamplePainting read_sample_painting(const std::string& path);

// Writes `painting` to `path` in the format above; throws std::runtime_error naming the path
// when it cannot be written.
void write_sample_painting(const std::string& path, const SamplePainting& painting);

}  // namespace impasto::bench
