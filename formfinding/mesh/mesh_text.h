#pragma once
// What the mesh readers (obj_reader, off_reader, ply_reader, stl_reader) share: locale-independent
// number parsing (std::from_chars), tokens and lines of a text buffer, and the one-line errors.
//
// Every fail*/check* function throws ff::Error "PATH[:LINE]: MESSAGE (check the file, or re-export
// it from the modelling program)"; a line <= 0 is left out.
#include <string>
#include <string_view>
#include <vector>

#include "formfinding/mesh/triangle_soup.h"

namespace ff::mesh_text {

// At most 24 characters of a token, non-printable ones as '?', "..." when cut.
std::string printable(std::string_view token);

// The whole token must be a number; a leading '+' is accepted. inf and nan parse (the callers
// reject them with a clearer message).
bool parseDouble(std::string_view s, double& value);
// The whole token must be an integer in the range of long long; a leading '+' is accepted.
bool parseInteger(std::string_view s, long long& value);

// Space, tab, \r, \f, \v (not \n: lines are split first).
bool isSpace(char c);
// Index of the first character that is neither isSpace nor '\n' (data.size() if none).
size_t firstContent(const std::string& data);

// Splits a line into whitespace-separated tokens (reusing `tokens`' storage).
void tokenize(std::string_view line, std::vector<std::string_view>& tokens);
// The line up to its first '#'.
std::string_view stripComment(std::string_view line);

// Iterates over the lines of a buffer, without the line terminator (\n or \r\n); counts from 1.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  bool next(std::string_view& line);
  int line() const { return line_; }          // the line last returned by next()
  size_t position() const { return pos_; }    // offset of the line after it

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 0;
};

// The file's bytes. Throws ff::Error "cannot read mesh PATH: ..." for a missing file, a folder, an
// unreadable file, or one that holds only white space ("the file is empty").
std::string readWholeFile(const std::string& path);

[[noreturn]] void fail(const std::string& path, int line, const std::string& message);

// "face F has N vertices: a face needs 3" / "...: only triangles are supported (triangulate it
// first)". `count` is a double: a PLY list length is read as one and may exceed any integer type.
std::string polygonMessage(long long face, double count);

// Replaces the last `count` (> 3) entries of `faces`, one polygon's corners, by its fan triangles
// (triangle_soup.h's Polygons::Fan); nothing for count <= 3.
void fanLastPolygon(std::vector<int>& faces, size_t count);

// Fails naming the vertex when a coordinate is inf or nan.
void checkFinite(const std::string& path, int line, const double (&p)[3], long long vertex);

// Fails for a face index outside [0, num_vertices); `lines` (optional) holds each face's line;
// one_based: the file counts vertices from 1 (the message shows the index as written).
void checkFaceRange(const std::string& path, const std::vector<int>& faces, size_t num_vertices,
                    const std::vector<int>* lines, bool one_based);

// coords (3 per vertex) and faces (3 per face) as a soup.
TriangleSoup makeSoup(const std::vector<double>& coords, const std::vector<int>& faces);

}  // namespace ff::mesh_text
