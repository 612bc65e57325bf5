#pragma once

// Reads the arrays of a VTU file as deal.II writes them (binary, zlib-compressed blocks behind
// a header of UInt32 sizes, both base64-encoded), so that tests compare the values a file
// holds, not its text.

#include <gtest/gtest.h>

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace sphfem::testing
{
inline std::vector<unsigned char> base64_decode(const std::string& text)
{
  static const std::string alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> bytes;
  unsigned int buffer = 0, bits = 0;
  for (const char c : text)
  {
    if (c == '=')
      break;
    const auto value = alphabet.find(c);
    if (value == std::string::npos)
      continue;
    buffer = (buffer << 6) | static_cast<unsigned int>(value);
    bits += 6;
    if (bits >= 8)
    {
      bits -= 8;
      bytes.push_back(static_cast<unsigned char>((buffer >> bits) & 0xff));
    }
  }
  return bytes;
}

/// The Float32 or Float64 array of the VTU text `vtu` whose DataArray has Name="`name`" (empty:
/// the points' coordinates), as doubles; empty (and a test failure) if there is none.
inline std::vector<double> vtu_array(const std::string& vtu, const std::string& name)
{
  const std::string tag = name.empty() ? "<Points>" : "Name=\"" + name + "\"";
  std::size_t at = vtu.find(tag);
  if (at == std::string::npos)
  {
    ADD_FAILURE() << "no DataArray '" << name << "'";
    return {};
  }
  at = vtu.find("<DataArray", name.empty() ? at : vtu.rfind("<DataArray", at));
  const std::size_t begin = vtu.find('>', at) + 1, end = vtu.find("</DataArray>", begin);
  const std::string opening = vtu.substr(at, begin - at);
  const bool single = opening.find("type=\"Float32\"") != std::string::npos;
  std::string text;
  for (std::size_t k = begin; k < end; ++k)
    if (!std::isspace(static_cast<unsigned char>(vtu[k])))
      text += vtu[k];
  // The header: the number of blocks, the block size, the last block's size, then each
  // block's compressed size, UInt32 each, encoded on its own.
  const auto first = base64_decode(text.substr(0, 24));
  std::uint32_t blocks = 0;
  std::memcpy(&blocks, first.data(), 4);
  const std::size_t header_bytes = 4 * (3 + blocks);
  const std::size_t header_chars = 4 * ((header_bytes + 2) / 3);
  const auto header = base64_decode(text.substr(0, header_chars));
  const auto compressed = base64_decode(text.substr(header_chars));
  std::vector<std::uint32_t> sizes(3 + blocks);
  std::memcpy(sizes.data(), header.data(), header_bytes);
  std::vector<unsigned char> data;
  std::size_t offset = 0;
  for (std::uint32_t b = 0; b < blocks; ++b)
  {
    uLongf size = b + 1 == blocks && sizes[2] > 0 ? sizes[2] : sizes[1];
    std::vector<unsigned char> block(size);
    EXPECT_EQ(uncompress(block.data(), &size, compressed.data() + offset, sizes[3 + b]), Z_OK);
    data.insert(data.end(), block.begin(), block.begin() + size);
    offset += sizes[3 + b];
  }
  std::vector<double> values;
  const std::size_t width = single ? 4 : 8;
  for (std::size_t k = 0; k + width <= data.size(); k += width)
  {
    if (single)
    {
      float value;
      std::memcpy(&value, data.data() + k, 4);
      values.push_back(value);
    }
    else
    {
      double value;
      std::memcpy(&value, data.data() + k, 8);
      values.push_back(value);
    }
  }
  return values;
}
} // namespace sphfem::testing
