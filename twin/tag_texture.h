// Texture images for the cell's tagged wooden cylinders: a wood surface carrying QR codes whose
// payload is the object's label (FAULTY, NON_FAULTY, NA: the paper's surrogate for inspection),
// laid out so that a tag faces the inspection camera at several rotations of the object.
//
// Two layouts of the same surface are produced; the MuJoCo model picks one:
//
// 1. Unwrapped (MakeTagTexture): one 2D image of the lateral surface. Column u runs around the
//    circumference, u / width = phi / (2 pi), phi measured counter-clockwise about the cylinder's
//    +z axis seen from above, from its +x axis; row v runs down the axis, row 0 at the top
//    (z = +half height), row height-1 at the bottom. Tag k (k = 0..tags-1) is centred at
//    phi = 2 pi k / tags and mid-height. Use it on a MESH cylinder whose vertices carry explicit
//    texture coordinates (s, t) = (phi / 2 pi, (h - z) / 2h) with a material whose texture has
//    type="2d". Do NOT put it on a primitive cylinder geom: MuJoCo 2.2.2 draws primitives with
//    OpenGL texgen, and for type="2d" it generates s = 0.5 x - 0.5, t = -0.5 y - 0.5 from the
//    unit-primitive object coordinates (render_gl3.c, settexture), i.e. a planar projection along
//    the cylinder axis: the side would show the texture's columns smeared into streaks.
//
// 2. Cube faces (MakeTagCubeFaces): six square images for a texture of type="cube" on a
//    PRIMITIVE cylinder geom (material texuniform="false"). For cube textures MuJoCo 2.2.2
//    generates (s, t, r) = (x, y, z) from the unit-cylinder object coordinates and samples the
//    cube map in that direction, with OpenGL's face-selection rules (major axis; +X face:
//    sc = -z, tc = -y; -X: sc = z, tc = -y; +Y: sc = x, tc = z; -Y: sc = x, tc = -z; +Z: sc = x,
//    tc = -y; -Z: sc = -x, tc = -y; face pixel column = (sc / |major| + 1) / 2, row likewise from
//    tc, row 0 first in the file). Each face image here is the unwrapped surface resampled
//    through that mapping, so the primitive cylinder shows the same surface as the mesh would
//    (within the tangent-projection sampling density). Seen from outside, the side faces appear
//    rotated by 0, 90, 180 or 270 degrees, never mirrored, so the QR codes stay decodable.
//    Face order = MuJoCo's file attributes: fileright (+X), fileleft (-X), fileup (+Y),
//    filedown (-Y), filefront (+Z, top cap), fileback (-Z, bottom cap).
//
// Verified 2026-12-13 with MuJoCo 2.2.2 itself (headless EGL, Mesa surfaceless, a throwaway
// program outside the repository): a 3 cm x 10 cm cylinder seen from 0.25 m by a 640x480
// camera, both as a primitive with these cube faces (fileright..fileback) and as a mesh with
// texcoord (phi / 2 pi, (h - z) / 2h) and the unwrapped texture as type="2d", renders the same
// image as tests/include/cylinder_view.h at the same rotation (orientation and layout match,
// not mirrored, not flipped; body euler z = +a shows what spin_rad = +a shows there), and the
// tag decodes at rotations 0, 90, 180, 270 degrees (zbar directly) and 25, -30 degrees
// (perception::DefectInspector, on the unwrapped view); the unwrapped texture as type="2d" on the
// primitive cylinder decodes at none of them. Note zbar 0.23 also decodes mirrored codes, so a
// decode alone would not prove the orientation: the comparison with the helper does.
//
// Sizing: the defaults (3 tags each filling 62 % of its share of the circumference, a 2-module
// quiet zone, 8100 px/m) were measured on the cell's 2 cm x 10 cm cylinders seen by the
// inspection camera (fovy 20) from 0.3 m, 48 objects, 6 views each
// (`conchrc perception eval-tags --objects 48 --seed 9 --views 6 --distance 0.3 --max-tilt 0.1
// --max-offset 0.01 --width 1280 --height 960`, 2026-12-14): the former layout (4 tags filling
// 70 %, 4-module quiet zone, 5400 px/m: 0.76 mm modules of 4 texture pixels) answered right for
// 56 % of the objects (40 % at 640x480); this one (1.04 mm modules of 8 texture pixels, so the
// cube faces' resampling keeps their edges sharp) for 96 %. zbar needs a few sharp image pixels
// per module, and fails on tags that wrap too far round the cylinder: filling 70 % (84 degrees
// of arc) read the synthetic views of tests/twin/tag_texture_test.cc less well, 55 % gave
// smaller modules and 85 % in the twin.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace conchrc::twin {

struct TagTextureSpec {
  // The QR payload, e.g. "FAULTY", "NON_FAULTY", "NA"; non-empty.
  std::string payload;
  // Cylinder radius and full height in metres (MuJoCo's cylinder size is radius, half-height).
  double radius_m = 0.03;
  double height_m = 0.10;
  // Tags evenly spaced around the circumference (per row), >= 1.
  int tags = 3;
  // Rows of tags along the axis, 1 or 2. One row is centred at mid-height. Two rows repeat the
  // same tags (same angles) towards either end, row_offset of the height from mid-height: Baxter
  // holds an object by one end with its fingers over 46 mm of the 100 mm (seen in the
  // scenario's renders, 2026-12-17), which covered mid-height tags whenever they turned towards
  // a finger; the row at the other end stays clear, whichever end is up.
  int rows = 2;
  double row_offset = 0.22;
  // Printed side of one tag including its quiet zone, metres around the circumference (arc
  // length) and along the axis; 0 picks 62 % of each tag's share of the circumference (the
  // rest is wood), at most 80 % of the height.
  double tag_side_m = 0.0;
  // Texture resolution, pixels per metre of surface; >= 1000.
  double pixels_per_metre = 8100.0;
  // White quiet zone around the code, in modules, >= 1 (the QR standard asks for 4; zbar reads
  // the cell's tags with 2, and the modules get larger for it).
  int quiet_zone_modules = 2;
  // Seed of the wood grain behind the tags.
  std::uint64_t wood_seed = 1;
};

// The QR code of `payload` as a CV_8UC1 module matrix, one pixel per module (0 black, 255 white),
// without quiet zone, from cv::QRCodeEncoder (error correction level M, automatic version).
// Throws std::invalid_argument for an empty payload or one the encoder rejects.
cv::Mat EncodeQrModules(const std::string& payload);

// Where MakeTagTexture prints the tags of `spec` and how large their modules come out.
struct TagLayout {
  std::vector<double> centre_phi_rad;  // tag k's centre angle about +z (see the file comment)
  std::vector<double> centre_z_m;      // each row's centre along +z from mid-height, m
  double side_m = 0.0;                 // printed side with the quiet zone, m of surface
  double module_m = 0.0;               // one module, m of surface
  int modules = 0;                     // modules across the code, without the quiet zone
};

// The layout of `spec`. Throws std::invalid_argument as MakeTagTexture does.
TagLayout DescribeTagLayout(const TagTextureSpec& spec);

// The unwrapped layout (see the file comment): CV_8UC3 BGR, width = round(2 pi r * ppm),
// height = round(h * ppm). Throws std::invalid_argument on a bad spec, including tags too small
// to print the code with at least 3 pixels per module, or tags that would overlap.
cv::Mat MakeTagTexture(const TagTextureSpec& spec);

// Resamples an unwrapped lateral-surface texture (any CV_8UC3 image in the unwrapped frame above,
// e.g. MakeTagTexture or a twin::SurfaceTexture) into the six cube faces for a primitive cylinder,
// each face_size x face_size, in MuJoCo's order right, left, up, down, front, back (see the file
// comment). The caps take the colour of the top/bottom rows at the same angle.
std::array<cv::Mat, 6> CylinderCubeFaces(const cv::Mat& unwrapped, int face_size = 512);
// The same into `faces`, six square CV_8UC3 images of one size (at least 16) whose pixels are
// written in place, e.g. views of one caller's buffer. Throws std::invalid_argument otherwise.
void CylinderCubeFacesInto(const cv::Mat& unwrapped, const std::array<cv::Mat, 6>& faces);

// MakeTagTexture followed by CylinderCubeFaces.
std::array<cv::Mat, 6> MakeTagCubeFaces(const TagTextureSpec& spec, int face_size = 512);

// PNG bytes of an 8-bit grey, BGR or BGRA image (libpng; lossless, the colour order of OpenCV's
// imwrite), e.g. for MuJoCo's virtual file system.
std::vector<unsigned char> EncodePng(const cv::Mat& image);

}  // namespace conchrc::twin
