// Reads back the binary little-endian PLY files `rsym export` writes (io/ply_writer.h), with
// Catch2 checks on their structure.
#pragma once

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace rsym::testing {

// A binary little-endian PLY as read back: per vertex property name, its values as doubles.
struct PlyData {
  std::vector<std::string> comments;
  std::vector<std::string> vertex_properties;  // in file order, x y z first
  std::map<std::string, std::vector<double>> vertex;
  std::vector<std::array<int, 3>> faces;
};

inline PlyData read_ply(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  PlyData ply;
  std::vector<std::string> types;
  int num_vertices = 0, num_faces = 0;
  for (std::string line; std::getline(in, line) && line != "end_header";) {
    std::istringstream words(line);
    std::string word, type, name;
    words >> word;
    if (word == "comment") ply.comments.push_back(line.substr(8));
    if (word == "element") {
      words >> name;
      (name == "vertex" ? num_vertices : num_faces) = [&] { int n; words >> n; return n; }();
    }
    if (word == "property" && num_faces == 0 && line.find("list") == std::string::npos) {
      words >> type >> name;
      types.push_back(type);
      ply.vertex_properties.push_back(name);
    }
  }
  for (int v = 0; v < num_vertices; ++v)
    for (std::size_t p = 0; p < types.size(); ++p) {
      double value = 0;
      if (types[p] == "uchar") {
        std::uint8_t x;
        in.read(reinterpret_cast<char*>(&x), 1);
        value = x;
      } else if (types[p] == "int") {
        std::int32_t x;
        in.read(reinterpret_cast<char*>(&x), 4);
        value = x;
      } else {
        REQUIRE(types[p] == "float");
        float x;
        in.read(reinterpret_cast<char*>(&x), 4);
        value = x;
      }
      ply.vertex[ply.vertex_properties[p]].push_back(value);
    }
  for (int f = 0; f < num_faces; ++f) {
    std::uint8_t corners = 0;
    std::array<int, 3> face{};
    in.read(reinterpret_cast<char*>(&corners), 1);
    REQUIRE(corners == 3);
    in.read(reinterpret_cast<char*>(face.data()), 12);
    ply.faces.push_back(face);
  }
  REQUIRE(in);
  CHECK(in.peek() == EOF);
  return ply;
}

}  // namespace rsym::testing
