// dgtex::TextureSystem: OpenImageIO's TextureSystem call shapes over dgtex's filters, so that a
// renderer written against OIIO (OSL, Arnold-, RenderMan-, Cycles-style shading) switches with
// a few lines changed — and a renderer that has dgtex's own J can still call Texture::sample.
//
// Conventions are OIIO's at this interface: (s, t) with t running *down* the image (dgtex's
// v = 1 − t), derivatives per screen pixel (∂s/∂x, ∂t/∂x, ∂s/∂y, ∂t/∂y), results in the
// file's channels from `firstchannel`, missing channels `fill`. Underneath, each lookup is
// dgtex's filter over the footprint J those derivatives define (the §7–§8 J, in dgtex's
// orientation): J = [[dsdx·swidth, −dtdx·twidth], [dsdy·swidth, −dtdy·twidth]] (rows ∂(u,v)/∂x
// and ∂(u,v)/∂y), with the blur added to each axis's extent.
//
// Files open through load_texture() (texture_file.hpp): tiled, MIP-mapped files (maketx's .tx)
// are read a tile at a time through one tile cache under "max_memory_MB", their levels as
// stored; untiled images are read whole and get dgtex's own pyramid (built once per file and
// wrap pair); UDIM patterns (<UDIM>) work as in scenes. `environment()` reads lat-long maps in
// the y-up orientation OIIO 2.4's lookups have for EXR, TIFF and maketx `--envlatl` files,
// with or without "oiio:updirection" (the comment in its texture code says RenderMan's z-up
// is the default; tests/shading/texture_system_test.cpp holds the two to agree), whole. Not
// here: texture3d() (dgtex has no volume textures).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "dgtex/math/conventions.hpp"
#include "dgtex/texture/filter_options.hpp"
#include "dgtex/texture/tile_cache.hpp"

namespace dgtex {

/// OIIO's TextureOpt, the fields dgtex honours (the rest have no dgtex meaning yet).
struct TextureOpt {
  /// OIIO's wrap modes; default: the file's ("wrapmodes" metadata, as maketx writes), else
  /// black, as OIIO does.
  enum class Wrap { default_wrap, black, clamp, periodic, mirror };
  int firstchannel = 0;
  Wrap swrap = Wrap::default_wrap, twrap = Wrap::default_wrap;
  /// dgtex's six filters; the default, anisotropic probes with `anisotropic` ≤ 32, is the one
  /// shaped like OIIO's default (MipModeDefault: anisotropic, trilinear probes).
  Filter filter = Filter::anisotropic;
  int anisotropic = 32;          ///< the largest anisotropy honoured
  float sblur = 0, tblur = 0;    ///< added to the footprint's extent along s, t (texture units)
  float swidth = 1, twidth = 1;  ///< multiply the derivatives
  float fill = 0;                ///< channels the file does not have
  const float* missingcolor = nullptr;  ///< a missing file's result (nchannels values), else fill
};

/// The batched calls' width and run mask (bit k: lane k runs), as OIIO's Tex::RunMask.
inline constexpr int kTextureBatchWidth = 16;
using RunMask = std::uint64_t;
inline constexpr RunMask kRunMaskOn = (RunMask(1) << kTextureBatchWidth) - 1;

class TextureSystem {
 public:
  struct TextureHandle;  ///< one file (opaque)
  struct Perthread;      ///< per-thread state (opaque; the lookups keep none yet)

  /// As OIIO: a system made by create() is released by destroy().
  static TextureSystem* create();
  static void destroy(TextureSystem* ts);
  ~TextureSystem();

  Perthread* get_perthread_info(Perthread* thread_info = nullptr);
  Perthread* create_thread_info();
  void destroy_thread_info(Perthread* thread_info);
  /// The handle of a file (opened on first use); never null — a missing or unreadable file's
  /// lookups return false and its missing colour, and geterror() says why.
  TextureHandle* get_texture_handle(const std::string& filename, Perthread* thread_info = nullptr);
  bool good(TextureHandle* handle);

  bool texture(TextureHandle* handle, Perthread* thread_info, TextureOpt& options, float s, float t,
               float dsdx, float dtdx, float dsdy, float dtdy, int nchannels, float* result,
               float* dresultds = nullptr, float* dresultdt = nullptr);
  bool texture(const std::string& filename, TextureOpt& options, float s, float t, float dsdx,
               float dtdx, float dsdy, float dtdy, int nchannels, float* result,
               float* dresultds = nullptr, float* dresultdt = nullptr);
  /// 16 lookups in OIIO's SOA layout: s[16], t[16], …; result[nchannels][16] (and the
  /// derivatives alike); lanes whose mask bit is clear are left untouched. Without derivatives
  /// asked for, the running lanes are one Texture::sample(span) call (trilinear lookups of a
  /// texture in memory: its batched path, whose LOD equals the one-lookup call's to float
  /// rounding); else each lane is the one-lookup call.
  bool texture(TextureHandle* handle, Perthread* thread_info, TextureOpt& options, RunMask mask,
               const float* s, const float* t, const float* dsdx, const float* dtdx,
               const float* dsdy, const float* dtdy, int nchannels, float* result,
               float* dresultds = nullptr, float* dresultdt = nullptr);

  /// A lat-long environment lookup along R, filtered over dR/dx, dR/dy (shading/environment.hpp).
  bool environment(TextureHandle* handle, Perthread* thread_info, TextureOpt& options,
                   const Vec3<float>& R, const Vec3<float>& dRdx, const Vec3<float>& dRdy,
                   int nchannels, float* result);
  bool environment(const std::string& filename, TextureOpt& options, const Vec3<float>& R,
                   const Vec3<float>& dRdx, const Vec3<float>& dRdy, int nchannels, float* result);

  /// OIIO's attributes that dgtex honours: "max_memory_MB", the tile cache's budget (default
  /// 1024; a change applies to files opened after it). False for any other name.
  bool attribute(const std::string& name, int value);
  bool getattribute(const std::string& name, int& value) const;
  /// The tile cache's counts (OIIO's getstats(), as numbers).
  TileCacheStats cache_stats() const;

  /// The errors since the last call (file names and reasons), then cleared.
  std::string geterror();

  TextureSystem(const TextureSystem&) = delete;
  TextureSystem& operator=(const TextureSystem&) = delete;

 private:
  TextureSystem();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dgtex
