// The C++ side of test_texture.py's bit-for-bit check: the library's batched Texture::sample()
// on lookups read from a file, without Python in between.
//   sample_texture_tool IMAGE WRAP FILTER IN OUT
// IN: N records of 6 float32 (u, v, J00, J01, J10, J11), J row-major; OUT: N × 4 float32.
// Exit 0, or 1 with a message for anything unreadable.
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "dgtex/math/enum_names.hpp"
#include "dgtex/texture/texture.hpp"

int main(int argc, char** argv) {
  using namespace dgtex;
  if (argc != 6) {
    std::cerr << "usage: sample_texture_tool IMAGE WRAP FILTER IN OUT\n";
    return 2;
  }
  ImageLoad l = load_image(argv[1]);
  const auto wrap = parse_name(kWrapNames, argv[2]);
  FilterOptions o;
  const auto filter = parse_name(kFilterNames, argv[3]);
  if (!l.ok() || !wrap || !filter) {
    std::cerr << "sample_texture_tool: " << (l.ok() ? "bad wrap or filter" : l.error) << '\n';
    return 1;
  }
  o.filter = *filter;
  std::vector<float> values;
  {
    std::ifstream again(argv[4], std::ios::binary);
    again.seekg(0, std::ios::end);
    values.resize(std::size_t(again.tellg()) / sizeof(float));
    again.seekg(0);
    again.read(reinterpret_cast<char*>(values.data()),
               std::streamsize(values.size() * sizeof(float)));
    if (!again || values.size() % 6) {
      std::cerr << "sample_texture_tool: " << argv[4] << ": not N × 6 float32\n";
      return 1;
    }
  }
  const Texture texture(std::move(l.image), *wrap);
  std::vector<TextureLookup> lookups(values.size() / 6);
  for (std::size_t k = 0; k < lookups.size(); ++k) {
    const float* r = &values[6 * k];
    lookups[k].uv = Vec2<float>(r[0], r[1]);
    lookups[k].j.duv_dij << r[2], r[3], r[4], r[5];
    lookups[k].j.status = Status::ok;
  }
  std::vector<TextureSample> out(lookups.size());
  texture.sample(lookups, out, o);
  std::vector<float> flat;
  for (const TextureSample& s : out)
    for (int c = 0; c < 4; ++c)
      flat.push_back(s.value(c));
  std::ofstream f(argv[5], std::ios::binary);
  f.write(reinterpret_cast<const char*>(flat.data()), std::streamsize(flat.size() * sizeof(float)));
  if (!f.flush()) {
    std::cerr << "sample_texture_tool: cannot write " << argv[5] << '\n';
    return 1;
  }
  return 0;
}
