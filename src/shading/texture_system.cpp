#include "dgtex/shading/texture_system.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <mutex>
#include <span>
#include <unordered_map>

#include "dgtex/shading/environment.hpp"
#include "dgtex/texture/texture.hpp"
#include "dgtex/texture/texture_file.hpp"

namespace dgtex {

struct TextureSystem::Perthread {};

struct TextureSystem::TextureHandle {
  std::string filename;
  std::once_flag loaded;
  bool ok = false;
  Texture base;  ///< as opened: cached (tiled files), stored levels, or an image's pyramid
  std::string error;
  Wrap file_s = Wrap::black, file_t = Wrap::black;  ///< the file's "wrapmodes" (OIIO: black)
  std::mutex mutex;  ///< guards making the textures below and the environment
  /// The texture under each (s, t) wrap pair, made on first use: read without a lock (the
  /// lookups' path), owned by `owned`.
  std::array<std::atomic<const Texture*>, 16> by_wrap{};
  std::array<std::unique_ptr<Texture>, 16> owned;
  std::unique_ptr<Environment> environment;
  std::string environment_error;
  std::atomic<bool> failure_reported{false};  ///< a tile read failed and geterror() says so
};

struct TextureSystem::Impl {
  std::mutex mutex;
  /// Tiled files' tiles, shared by every file ("max_memory_MB"; OIIO's default, 1 GiB).
  int max_memory_mb = 1024;
  std::shared_ptr<TileCache> cache = std::make_shared<TileCache>(std::size_t(1024) << 20);
  std::unordered_map<std::string, std::unique_ptr<TextureHandle>> files;
  std::string errors;
  Perthread shared;
  void error(const std::string& e) {
    std::lock_guard<std::mutex> lock(mutex);
    errors += (errors.empty() ? "" : "\n") + e;
  }
  /// Whether a tile of the handle's texture could not be read (its texels are zeros): the
  /// lookup says false, and geterror() names the file and the tile, once.
  bool failed(TextureHandle& h, const Texture& tex) {
    const bool f = texture_failed(tex);
    if (f && !h.failure_reported.exchange(true))
      for (const std::string& e : texture_errors(tex))
        error(e);
    return f;
  }
};

namespace {

Wrap wrap_of(const std::string& name, Wrap fallback) {
  if (name == "black") return Wrap::black;
  if (name == "clamp") return Wrap::clamp;
  if (name == "periodic") return Wrap::repeat;
  if (name == "mirror") return Wrap::mirror;
  return fallback;
}

Wrap wrap_of(TextureOpt::Wrap w, Wrap file) {
  switch (w) {
    case TextureOpt::Wrap::black:
      return Wrap::black;
    case TextureOpt::Wrap::clamp:
      return Wrap::clamp;
    case TextureOpt::Wrap::periodic:
      return Wrap::repeat;
    case TextureOpt::Wrap::mirror:
      return Wrap::mirror;
    default:
      return file;
  }
}

/// The dgtex filter an OIIO-shaped option set asks for.
FilterOptions filter_options(const TextureOpt& o) {
  FilterOptions fo;
  fo.filter = o.filter;
  fo.max_anisotropy = float(std::clamp(o.anisotropic, 1, 1024));
  return fo;
}

/// OIIO's (∂s/∂x, ∂t/∂x, ∂s/∂y, ∂t/∂y) → dgtex's J (v = 1 − t; rows ∂/∂x, ∂/∂y), with the
/// options' widths and blurs.
TextureJacobian<float> footprint_of(const TextureOpt& o, float dsdx, float dtdx, float dsdy,
                                    float dtdy) {
  TextureJacobian<float> j;
  j.duv_dij << dsdx * o.swidth, -dtdx * o.twidth, dsdy * o.swidth, -dtdy * o.twidth;
  j.status = Status::ok;
  const float blur[2] = {o.sblur, o.tblur};
  for (int a = 0; a < 2; ++a) {
    if (!(blur[a] > 0)) continue;
    const float extent = j.duv_dij.col(a).norm();
    if (extent > 0)
      j.duv_dij.col(a) *= (extent + blur[a]) / extent;
    else
      j.duv_dij(a, a) = blur[a];
  }
  return j;
}

/// The handle's texture under the options' wrap modes.
const Texture& texture_for(TextureSystem::TextureHandle& h, const TextureOpt& o) {
  const Wrap ws = wrap_of(o.swrap, h.file_s), wt = wrap_of(o.twrap, h.file_t);
  const std::size_t k = std::size_t(ws) * 4 + std::size_t(wt);
  if (const Texture* t = h.by_wrap[k].load(std::memory_order_acquire)) return *t;
  std::lock_guard<std::mutex> lock(h.mutex);
  if (!h.owned[k]) {
    h.owned[k] = std::make_unique<Texture>(h.base.rewrapped(ws, wt));
    h.by_wrap[k].store(h.owned[k].get(), std::memory_order_release);
  }
  return *h.owned[k];
}

/// Result channel c: the file's channel firstchannel + c of `v` (which has `channels`), else fill.
float channel_of(const TextureOpt& o, const Eigen::Array4f& v, int channels, int c) {
  const int ch = o.firstchannel + c;
  return ch >= 0 && ch < channels ? v(ch) : o.fill;
}

void fill_missing(const TextureOpt& o, int nchannels, float* result, float* ds, float* dt,
                  int stride = 1) {
  for (int c = 0; c < nchannels; ++c) {
    result[c * stride] = o.missingcolor ? o.missingcolor[c] : o.fill;
    if (ds) ds[c * stride] = 0;
    if (dt) dt[c * stride] = 0;
  }
}

}  // namespace

TextureSystem::TextureSystem() : impl_(std::make_unique<Impl>()) {}
TextureSystem::~TextureSystem() = default;

TextureSystem* TextureSystem::create() {
  return new TextureSystem();
}
void TextureSystem::destroy(TextureSystem* ts) {
  delete ts;
}

TextureSystem::Perthread* TextureSystem::get_perthread_info(Perthread* thread_info) {
  return thread_info ? thread_info : &impl_->shared;
}
TextureSystem::Perthread* TextureSystem::create_thread_info() {
  return new Perthread();
}
void TextureSystem::destroy_thread_info(Perthread* thread_info) {
  if (thread_info != &impl_->shared) delete thread_info;
}

TextureSystem::TextureHandle* TextureSystem::get_texture_handle(const std::string& filename,
                                                                Perthread*) {
  TextureHandle* h;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    std::unique_ptr<TextureHandle>& slot = impl_->files[filename];
    if (!slot) {
      slot = std::make_unique<TextureHandle>();
      slot->filename = filename;
    }
    h = slot.get();
  }
  std::call_once(h->loaded, [&] {
    // OIIO's TextureSystem returns the stored values: no colour decoding here. Tiled files go
    // through the tile cache, their MIP levels as stored.
    TextureFileOptions options;
    options.transfer = Transfer::linear;
    options.wrap_u = options.wrap_v = Wrap::black;
    {
      std::lock_guard<std::mutex> lock(impl_->mutex);
      options.cache = impl_->cache;
    }
    TextureLoad l = load_texture(filename, options);
    if (!l.ok()) {
      h->error = l.error;
      impl_->error(l.error);
      return;
    }
    if (auto in = OIIO::ImageInput::open(filename)) {
      const OIIO::ImageSpec& spec = in->spec();
      const std::string modes = spec.get_string_attribute("wrapmodes");
      const std::size_t comma = modes.find(',');
      h->file_s = wrap_of(modes.substr(0, comma), Wrap::black);
      h->file_t = wrap_of(comma == std::string::npos ? modes : modes.substr(comma + 1), h->file_s);
    }
    h->base = std::move(l.texture);
    h->ok = true;
  });
  return h;
}

bool TextureSystem::good(TextureHandle* handle) {
  return handle && handle->ok;
}

bool TextureSystem::texture(TextureHandle* h, Perthread*, TextureOpt& o, float s, float t,
                            float dsdx, float dtdx, float dsdy, float dtdy, int nchannels,
                            float* result, float* dresultds, float* dresultdt) {
  if (!h || !h->ok) {
    fill_missing(o, nchannels, result, dresultds, dresultdt);
    return false;
  }
  const Texture* tex = &texture_for(*h, o);
  const TextureJacobian<float> j = footprint_of(o, dsdx, dtdx, dsdy, dtdy);
  const FilterOptions fo = filter_options(o);
  const auto lookup = [&](float u, float v) { return tex->sample(Vec2<float>(u, v), j, fo).value; };
  const Eigen::Array4f value = lookup(s, 1 - t);
  const bool failed = impl_->failed(*h, *tex);
  const auto channel = [&](const Eigen::Array4f& v, int c) {
    return channel_of(o, v, tex->channels(), c);
  };
  for (int c = 0; c < nchannels; ++c)
    result[c] = channel(value, c);
  if (dresultds || dresultdt) {
    // ∂result/∂s and ∂t by central differences of the filtered lookup, half a footprint (at
    // least half a texel) apart: the derivative of what is returned, not of the raw texels.
    const float hs = std::max(0.5f / tex->level_width(0), 0.5f * j.duv_dij.col(0).norm());
    const float ht = std::max(0.5f / tex->level_height(0), 0.5f * j.duv_dij.col(1).norm());
    const Eigen::Array4f sp = lookup(s + hs, 1 - t), sm = lookup(s - hs, 1 - t);
    const Eigen::Array4f tp = lookup(s, 1 - (t + ht)), tm = lookup(s, 1 - (t - ht));
    for (int c = 0; c < nchannels; ++c) {
      if (dresultds) dresultds[c] = (channel(sp, c) - channel(sm, c)) / (2 * hs);
      if (dresultdt) dresultdt[c] = (channel(tp, c) - channel(tm, c)) / (2 * ht);
    }
  }
  return !failed;
}

bool TextureSystem::texture(const std::string& filename, TextureOpt& o, float s, float t,
                            float dsdx, float dtdx, float dsdy, float dtdy, int nchannels,
                            float* result, float* dresultds, float* dresultdt) {
  return texture(get_texture_handle(filename), nullptr, o, s, t, dsdx, dtdx, dsdy, dtdy, nchannels,
                 result, dresultds, dresultdt);
}

bool TextureSystem::texture(TextureHandle* h, Perthread* thread_info, TextureOpt& o, RunMask mask,
                            const float* s, const float* t, const float* dsdx, const float* dtdx,
                            const float* dsdy, const float* dtdy, int nchannels, float* result,
                            float* dresultds, float* dresultdt) {
  constexpr int W = kTextureBatchWidth;
  if (h && h->ok && !dresultds && !dresultdt) {
    // The running lanes as one Texture::sample(span) call: for trilinear lookups of a texture
    // in memory, the batched path (texture.hpp); the rest, the one-lookup call per lane.
    const Texture& tex = texture_for(*h, o);
    TextureLookup lookups[W];
    TextureSample samples[W];
    int lane[W], n = 0;
    for (int k = 0; k < W; ++k)
      if (mask >> k & 1) {
        lookups[n] = {Vec2<float>(s[k], 1 - t[k]),
                      footprint_of(o, dsdx[k], dtdx[k], dsdy[k], dtdy[k])};
        lane[n++] = k;
      }
    tex.sample(std::span<const TextureLookup>(lookups, std::size_t(n)),
               std::span<TextureSample>(samples, std::size_t(n)), filter_options(o));
    const bool failed = impl_->failed(*h, tex);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < nchannels; ++c)
        result[c * W + lane[i]] = channel_of(o, samples[i].value, tex.channels(), c);
    return !failed;
  }
  bool ok = true;
  float one[4 * 3];  // up to 4 channels per lane, then scattered to SOA
  for (int k = 0; k < W; ++k) {
    if (!(mask >> k & 1)) continue;
    const int n = std::min(nchannels, 4);
    ok = texture(h, thread_info, o, s[k], t[k], dsdx[k], dtdx[k], dsdy[k], dtdy[k], n, one,
                 dresultds ? one + 4 : nullptr, dresultdt ? one + 8 : nullptr) &&
         ok;
    for (int c = 0; c < nchannels; ++c) {
      result[c * W + k] = c < 4 ? one[c] : o.fill;
      if (dresultds) dresultds[c * W + k] = c < 4 ? one[4 + c] : 0;
      if (dresultdt) dresultdt[c * W + k] = c < 4 ? one[8 + c] : 0;
    }
  }
  return ok;
}

bool TextureSystem::environment(TextureHandle* h, Perthread*, TextureOpt& o, const Vec3<float>& R,
                                const Vec3<float>& dRdx, const Vec3<float>& dRdy, int nchannels,
                                float* result) {
  if (!h || !h->ok) {
    fill_missing(o, nchannels, result, nullptr, nullptr);
    return false;
  }
  const Environment* env;
  {
    std::lock_guard<std::mutex> lock(h->mutex);
    if (!h->environment && h->environment_error.empty()) {
      // A lat-long map is read whole (its importance-sampling tables need every texel).
      ImageLoad l = load_image(h->filename, Transfer::linear, ImageUse::texture);
      try {
        if (!l.ok()) throw std::invalid_argument(l.error);
        h->environment = std::make_unique<Environment>(std::move(l.image));
      } catch (const std::invalid_argument& e) {
        h->environment_error = l.ok() ? h->filename + ": " + e.what() : l.error;
        impl_->error(h->environment_error);
      }
    }
    env = h->environment.get();
  }
  if (!env) {
    fill_missing(o, nchannels, result, nullptr, nullptr);
    return false;
  }
  const FilterOptions fo = filter_options(o);
  Mat23<double> dr;
  dr << (dRdx * o.swidth).cast<double>(), (dRdy * o.twidth).cast<double>();
  const Vec3<double> v = env->lookup(R.cast<double>(), dr, fo);
  const Eigen::Array4f value(float(v(0)), float(v(1)), float(v(2)), 0.0f);
  for (int c = 0; c < nchannels; ++c)
    result[c] = channel_of(o, value, h->base.channels() <= 2 ? 1 : 3, c);
  return true;
}

bool TextureSystem::environment(const std::string& filename, TextureOpt& o, const Vec3<float>& R,
                                const Vec3<float>& dRdx, const Vec3<float>& dRdy, int nchannels,
                                float* result) {
  return environment(get_texture_handle(filename), nullptr, o, R, dRdx, dRdy, nchannels, result);
}

bool TextureSystem::attribute(const std::string& name, int value) {
  if (name != "max_memory_MB" || value < 1) return false;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->max_memory_mb = value;
  impl_->cache = std::make_shared<TileCache>(std::size_t(value) << 20);
  return true;
}

bool TextureSystem::getattribute(const std::string& name, int& value) const {
  if (name != "max_memory_MB") return false;
  std::lock_guard<std::mutex> lock(impl_->mutex);
  value = impl_->max_memory_mb;
  return true;
}

TileCacheStats TextureSystem::cache_stats() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->cache->stats();
}

std::string TextureSystem::geterror() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::string e;
  std::swap(e, impl_->errors);
  return e;
}

}  // namespace dgtex
