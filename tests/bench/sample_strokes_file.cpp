#include "sample_strokes_file.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>

namespace impasto::bench {

namespace {

constexpr char kMagic[8] = {'I', 'M', 'P', 'S', 'T', 'R', 'K', '1'};

template <typename T> constexpr char type_code();
template <> constexpr char type_code<float>() { return 'f'; }
template <> constexpr char type_code<double>() { return 'd'; }
template <> constexpr char type_code<int32_t>() { return 'i'; }
template <> constexpr char type_code<uint32_t>() { return 'u'; }

size_t type_size(char code) {
  switch (code) {
    case 'f': case 'i': case 'u': return 4;
    case 'd': return 8;
    case 's': return 1;
    default: return 0;
  }
}

const char* type_name(char code) {
  switch (code) {
    case 'f': return "float32";
    case 'd': return "float64";
    case 'i': return "int32";
    case 'u': return "uint32";
    case 's': return "string";
    default: return "unknown";
  }
}

struct Entry {
  char type = 0;
  std::vector<uint64_t> shape;
  const char* data = nullptr;
  size_t bytes = 0;
};

// The entries of a file held in memory; every accessor checks type and shape.
class EntryReader {
 public:
  explicit EntryReader(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail("cannot be opened");
    bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) fail("cannot be read");
    char magic[sizeof(kMagic)];
    take(magic, sizeof magic, "the header");
    if (std::memcmp(magic, kMagic, sizeof kMagic) != 0) fail("is not a sample strokes file (bad magic)");
    const uint32_t count = scalar_from_file<uint32_t>("the header");
    for (uint32_t index = 0; index < count; ++index) {
      const std::string where = "entry " + std::to_string(index);
      const uint32_t length = scalar_from_file<uint32_t>(where);
      std::string name(need(length, where), '\0');
      take(name.data(), length, where);
      Entry entry;
      entry.type = scalar_from_file<char>("entry '" + name + "'");
      if (type_size(entry.type) == 0) fail("entry '" + name + "' has an unknown type code");
      const uint8_t ndim = scalar_from_file<uint8_t>("entry '" + name + "'");
      size_t count_values = 1;
      for (uint8_t d = 0; d < ndim; ++d) {
        const uint64_t extent = scalar_from_file<uint64_t>("entry '" + name + "'");
        if (__builtin_mul_overflow(count_values, extent, &count_values))
          fail("entry '" + name + "' has extents whose product overflows");
        entry.shape.push_back(extent);
      }
      size_t bytes = 0;
      if (__builtin_mul_overflow(count_values, type_size(entry.type), &bytes))
        fail("entry '" + name + "' has extents whose product overflows");
      entry.bytes = need(bytes, "entry '" + name + "'");
      entry.data = bytes_.data() + offset_;
      offset_ += entry.bytes;
      if (!entries_.emplace(name, entry).second) fail("has two entries named '" + name + "'");
    }
    if (offset_ != bytes_.size())
      fail("has " + std::to_string(bytes_.size() - offset_) + " bytes after its last entry");
  }

  bool has(const std::string& name) const { return entries_.count(name) != 0; }

  // The values of an array entry of type T whose shape matches `shape` (-1: any extent).
  template <typename T>
  std::vector<T> array(const std::string& name, const std::vector<int64_t>& shape,
                       std::vector<uint64_t>* extents = nullptr) const {
    const Entry& e = entry(name, type_code<T>());
    bool matches = e.shape.size() == shape.size();
    for (size_t d = 0; matches && d < shape.size(); ++d)
      matches = shape[d] < 0 || e.shape[d] == uint64_t(shape[d]);
    if (!matches) {
      std::ostringstream got, want;
      for (uint64_t x : e.shape) got << x << ' ';
      for (int64_t x : shape) want << (x < 0 ? std::string("n") : std::to_string(x)) << ' ';
      fail("entry '" + name + "' has shape ( " + got.str() + ") instead of ( " + want.str() + ")");
    }
    if (extents) *extents = e.shape;
    std::vector<T> values(e.bytes / sizeof(T));
    std::memcpy(values.data(), e.data, e.bytes);
    return values;
  }

  template <typename T>
  T scalar(const std::string& name) const { return array<T>(name, {})[0]; }

  std::string string(const std::string& name) const {
    const Entry& e = entry(name, 's');
    if (e.shape.size() != 1) fail("entry '" + name + "' is not a 1-D string");
    return std::string(e.data, e.bytes);
  }

  ImageFloat image(const std::string& name) const {
    std::vector<uint64_t> extents;
    const std::vector<float> values = array<float>(name, {-1, -1}, &extents);
    ImageFloat image{int(extents[1]), int(extents[0])};
    std::copy(values.begin(), values.end(), image.data());
    return image;
  }

  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error("sample strokes file '" + path_ + "' " + problem);
  }

 private:
  const Entry& entry(const std::string& name, char type) const {
    const auto found = entries_.find(name);
    if (found == entries_.end()) fail("lacks the entry '" + name + "'");
    if (found->second.type != type)
      fail("entry '" + name + "' is " + type_name(found->second.type) + ", expected " +
           type_name(type));
    return found->second;
  }
  size_t need(size_t bytes, const std::string& where) const {
    if (bytes > bytes_.size() - offset_)
      fail("is truncated in " + where + " (" + std::to_string(bytes) + " bytes needed, " +
           std::to_string(bytes_.size() - offset_) + " left)");
    return bytes;
  }
  void take(void* out, size_t bytes, const std::string& where) {
    need(bytes, where);
    std::memcpy(out, bytes_.data() + offset_, bytes);
    offset_ += bytes;
  }
  template <typename T>
  T scalar_from_file(const std::string& where) {
    T value;
    take(&value, sizeof value, where);
    return value;
  }

  std::string path_;
  std::vector<char> bytes_;
  size_t offset_ = 0;
  std::map<std::string, Entry> entries_;
};

class EntryWriter {
 public:
  template <typename T>
  void array(const std::string& name, const std::vector<uint64_t>& shape, const T* values) {
    size_t count = 1;
    for (uint64_t extent : shape) count *= size_t(extent);
    header(name, type_code<T>(), shape);
    append(values, count * sizeof(T));
  }
  template <typename T>
  void scalar(const std::string& name, T value) { array<T>(name, {}, &value); }
  void string(const std::string& name, const std::string& value) {
    header(name, 's', {uint64_t(value.size())});
    append(value.data(), value.size());
  }
  void image(const std::string& name, const ImageFloat& image) {
    array(name, {uint64_t(image.height()), uint64_t(image.width())}, image.data());
  }

  void save(const std::string& path) const {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(kMagic, sizeof kMagic);
    const uint32_t count = entry_count_;
    out.write(reinterpret_cast<const char*>(&count), sizeof count);
    out.write(body_.data(), std::streamsize(body_.size()));
    if (!out) throw std::runtime_error("sample strokes file '" + path + "' cannot be written");
  }

 private:
  void header(const std::string& name, char type, const std::vector<uint64_t>& shape) {
    const uint32_t length = uint32_t(name.size());
    append(&length, sizeof length);
    append(name.data(), name.size());
    append(&type, 1);
    const uint8_t ndim = uint8_t(shape.size());
    append(&ndim, 1);
    append(shape.data(), shape.size() * sizeof(uint64_t));
    ++entry_count_;
  }
  void append(const void* data, size_t bytes) {
    const char* begin = static_cast<const char*>(data);
    body_.insert(body_.end(), begin, begin + bytes);
  }
  std::vector<char> body_;
  uint32_t entry_count_ = 0;
};

// Vec3f / Vec2f arrays from (n, N) float arrays and back.
template <typename V, int N>
std::vector<V> vectors(const std::vector<float>& flat) {
  std::vector<V> out(flat.size() / N);
  for (size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < N; ++k) out[i][k] = flat[i * N + k];
  return out;
}
template <typename V, int N>
std::vector<float> flatten(const std::vector<V>& vectors) {
  std::vector<float> flat(vectors.size() * N);
  for (size_t i = 0; i < vectors.size(); ++i)
    for (int k = 0; k < N; ++k) flat[i * N + k] = vectors[i][k];
  return flat;
}

const char* sensor_fit_name(SensorFit fit) {
  switch (fit) {
    case SensorFit::Horizontal: return "HORIZONTAL";
    case SensorFit::Vertical: return "VERTICAL";
    default: return "AUTO";
  }
}

const char* method_name(CompositeMethod method) {
  switch (method) {
    case CompositeMethod::MixedOrder: return "MIXED_ORDER";
    case CompositeMethod::DepthOnly: return "DEPTH_ONLY";
    default: return "DEPTH_OFFSET";
  }
}

// The per-stroke float fields, by entry name.
template <typename Strokes_>
auto per_stroke_floats(Strokes_& s) {
  return std::vector<std::pair<const char*, decltype(&s.width_px)>>{
      {"width_px", &s.width_px},           {"spacing", &s.spacing},
      {"flow", &s.flow},                   {"pressure_width", &s.pressure_width},
      {"pressure_flow", &s.pressure_flow}, {"jitter_rotation", &s.jitter_rotation},
      {"jitter_flow", &s.jitter_flow},     {"jitter_width", &s.jitter_width},
      {"opacity", &s.opacity}};
}

Strokes read_strokes(const EntryReader& file) {
  Strokes s;
  s.position = vectors<Vec3f, 3>(file.array<float>("strokes.position", {-1, 3}));
  const int64_t points = int64_t(s.position.size());
  s.world_radius = file.array<float>("strokes.world_radius", {points});
  s.pressure = file.array<float>("strokes.pressure", {points});
  s.reference_screen = vectors<Vec2f, 2>(file.array<float>("strokes.reference_screen", {points, 2}));
  s.stroke_start = file.array<int32_t>("strokes.stroke_start", {-1});
  if (s.stroke_start.empty()) file.fail("entry 'strokes.stroke_start' is empty (it needs S + 1 offsets)");
  const int64_t strokes = int64_t(s.stroke_start.size()) - 1;
  s.color = vectors<Vec3f, 3>(file.array<float>("strokes.color", {strokes, 3}));
  for (auto& [name, field] : per_stroke_floats(s))
    *field = file.array<float>(std::string("strokes.") + name, {strokes});
  s.stroke_number = file.array<int32_t>("strokes.stroke_number", {strokes});
  s.seed = file.array<uint32_t>("strokes.seed", {strokes});
  s.brush = file.array<int32_t>("strokes.brush", {strokes});
  return s;
}

// Each array with its own length, so that a reader sees inconsistent strokes as they are.
void write_strokes(EntryWriter& file, const Strokes& s) {
  const auto n = [](const auto& values) { return uint64_t(values.size()); };
  file.array("strokes.position", {n(s.position), 3}, flatten<Vec3f, 3>(s.position).data());
  file.array("strokes.world_radius", {n(s.world_radius)}, s.world_radius.data());
  file.array("strokes.pressure", {n(s.pressure)}, s.pressure.data());
  file.array("strokes.reference_screen", {n(s.reference_screen), 2},
             flatten<Vec2f, 2>(s.reference_screen).data());
  file.array("strokes.stroke_start", {n(s.stroke_start)}, s.stroke_start.data());
  file.array("strokes.color", {n(s.color), 3}, flatten<Vec3f, 3>(s.color).data());
  for (auto& [name, field] : per_stroke_floats(s))
    file.array(std::string("strokes.") + name, {n(*field)}, field->data());
  file.array("strokes.stroke_number", {n(s.stroke_number)}, s.stroke_number.data());
  file.array("strokes.seed", {n(s.seed)}, s.seed.data());
  file.array("strokes.brush", {n(s.brush)}, s.brush.data());
}

// The doubles of BlenderCameraParams, by entry name.
template <typename Params>
auto camera_doubles(Params& p) {
  return std::vector<std::pair<const char*, decltype(&p.lens_mm)>>{
      {"lens_mm", &p.lens_mm},         {"ortho_scale", &p.ortho_scale},
      {"sensor_width_mm", &p.sensor_width_mm}, {"sensor_height_mm", &p.sensor_height_mm},
      {"shift_x", &p.shift_x},         {"shift_y", &p.shift_y},
      {"clip_start", &p.clip_start},   {"clip_end", &p.clip_end},
      {"pixel_aspect_x", &p.pixel_aspect_x}, {"pixel_aspect_y", &p.pixel_aspect_y}};
}

SampleView read_view(const EntryReader& file, const std::string& name) {
  SampleView view{name, {}};
  BlenderCameraParams& p = view.params;
  const std::string prefix = "view." + name + ".";
  const std::vector<double> m = file.array<double>(prefix + "world_from_camera", {4, 4});
  // Row-major m[row][column] to GLM's column-major [column][row].
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) p.world_from_camera[c][r] = m[size_t(r) * 4 + size_t(c)];
  p.perspective = file.scalar<int32_t>(prefix + "perspective") != 0;
  for (auto& [field, value] : camera_doubles(p)) *value = file.scalar<double>(prefix + field);
  p.resolution_x = file.scalar<int32_t>(prefix + "resolution_x");
  p.resolution_y = file.scalar<int32_t>(prefix + "resolution_y");
  try {
    p.sensor_fit = parse_sensor_fit(file.string(prefix + "sensor_fit"));
    Camera::from_blender(p);
  } catch (const std::invalid_argument& error) {
    file.fail("view '" + name + "': " + error.what());
  }
  return view;
}

void write_view(EntryWriter& file, const SampleView& view) {
  const BlenderCameraParams& p = view.params;
  const std::string prefix = "view." + view.name + ".";
  double m[16];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m[r * 4 + c] = p.world_from_camera[c][r];
  file.array(prefix + "world_from_camera", {4, 4}, m);
  file.scalar<int32_t>(prefix + "perspective", p.perspective ? 1 : 0);
  for (auto& [field, value] : camera_doubles(p)) file.scalar(prefix + field, *value);
  file.string(prefix + "sensor_fit", sensor_fit_name(p.sensor_fit));
  file.scalar<int32_t>(prefix + "resolution_x", p.resolution_x);
  file.scalar<int32_t>(prefix + "resolution_y", p.resolution_y);
}

// The doubles of RenderSettings, by entry name.
template <typename Settings>
auto setting_doubles(Settings& s) {
  return std::vector<std::pair<const char*, decltype(&s.smoothing)>>{
      {"depth_offset_per_stroke", &s.depth_offset_per_stroke},
      {"paint_order_window", &s.paint_order_window},
      {"paint_order_window_growth", &s.paint_order_window_growth},
      {"smoothing", &s.smoothing}};
}

}  // namespace

std::vector<Brush> SamplePainting::brushes() const {
  std::vector<Brush> out;
  for (const ImageFloat& alpha : brush_alphas) out.push_back(Brush::from_alpha(alpha));
  return out;
}

std::optional<CanvasTexture> SamplePainting::canvas_texture() const {
  if (!canvas_alpha) return std::nullopt;
  return CanvasTexture::from_alpha(*canvas_alpha, canvas_tile_px);
}

Camera SamplePainting::camera(const std::string& name) const {
  std::string names;
  for (const SampleView& view : views) {
    if (view.name == name) return Camera::from_blender(view.params);
    names += (names.empty() ? "" : ", ") + view.name;
  }
  throw std::invalid_argument("the sample has no view '" + name + "' (it has: " + names + ")");
}

SamplePainting read_sample_painting(const std::string& path) {
  const EntryReader file(path);
  SamplePainting painting;
  painting.strokes = read_strokes(file);
  const int32_t brush_count = file.scalar<int32_t>("brush_count");
  if (brush_count < 0) file.fail("has a negative brush_count");
  for (int32_t k = 0; k < brush_count; ++k)
    painting.brush_alphas.push_back(file.image("brush." + std::to_string(k) + ".alpha"));
  try {
    validate_strokes(painting.strokes, brush_count);
  } catch (const std::invalid_argument& error) {
    file.fail(std::string("has bad strokes: ") + error.what());
  }
  if (file.has("canvas_texture.alpha") || file.has("canvas_texture.tile_px")) {
    painting.canvas_alpha = file.image("canvas_texture.alpha");
    painting.canvas_tile_px = file.scalar<double>("canvas_texture.tile_px");
  }
  RenderSettings& settings = painting.settings;
  try {
    settings.method = parse_composite_method(file.string("settings.method"));
  } catch (const std::invalid_argument& error) {
    file.fail(error.what());
  }
  for (auto& [field, value] : setting_doubles(settings))
    *value = file.scalar<double>(std::string("settings.") + field);
  settings.fragment_memory_budget = size_t(file.scalar<double>("settings.fragment_memory_budget"));
  settings.tile_size = file.scalar<int32_t>("settings.tile_size");
  const std::vector<float> background = file.array<float>("settings.background", {4});
  settings.background = Vec4f(background[0], background[1], background[2], background[3]);
  std::istringstream names(file.string("views"));
  for (std::string name; std::getline(names, name);)
    if (!name.empty()) painting.views.push_back(read_view(file, name));
  return painting;
}

void write_sample_painting(const std::string& path, const SamplePainting& painting) {
  EntryWriter file;
  write_strokes(file, painting.strokes);
  file.scalar<int32_t>("brush_count", int32_t(painting.brush_alphas.size()));
  for (size_t k = 0; k < painting.brush_alphas.size(); ++k)
    file.image("brush." + std::to_string(k) + ".alpha", painting.brush_alphas[k]);
  if (painting.canvas_alpha) {
    file.image("canvas_texture.alpha", *painting.canvas_alpha);
    file.scalar("canvas_texture.tile_px", painting.canvas_tile_px);
  }
  const RenderSettings& settings = painting.settings;
  file.string("settings.method", method_name(settings.method));
  for (auto& [field, value] : setting_doubles(settings))
    file.scalar(std::string("settings.") + field, *value);
  file.scalar("settings.fragment_memory_budget", double(settings.fragment_memory_budget));
  file.scalar<int32_t>("settings.tile_size", settings.tile_size);
  const float background[4] = {settings.background.x, settings.background.y,
                               settings.background.z, settings.background.w};
  file.array("settings.background", {4}, background);
  std::string names;
  for (const SampleView& view : painting.views) names += view.name + "\n";
  file.string("views", names);
  for (const SampleView& view : painting.views) write_view(file, view);
  file.save(path);
}

}  // namespace impasto::bench
