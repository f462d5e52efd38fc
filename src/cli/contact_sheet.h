// A contact sheet: thumbnails of a sequence's frames in a grid, left to right and top to bottom,
// for a quick look at an animation in one PNG.
#pragma once

#include <atomic>
#include <string>
#include <vector>

namespace rm::cli {

class ContactSheet {
 public:
  // count thumbnails of frames frameWidth x frameHeight, each at most maxThumbWidth wide.
  ContactSheet(int count, int frameWidth, int frameHeight, int maxThumbWidth = 320);
  // Thumbnail `slot` (0 .. count - 1) from an image's display RGB (interleaved, [0, 1]), with
  // its frame number in its bottom-left corner (white on a dark box).
  void add(int slot, const std::vector<float>& rgb, int width, int height, int frame);
  // The number's box in thumbnail `slot`: x, y, width, height in sheet pixels, and the scale.
  struct Label {
    int x, y, width, height, scale;
  };
  Label label(int slot, int frame) const;
  void write(const std::string& path, const std::atomic<bool>* cancel) const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int count_, cols_, rows_, thumbW_, thumbH_, width_, height_;
  static constexpr int kGap = 4;
  std::vector<float> rgb_;
};

// The slots of a sheet of at most 16 frames: every Nth of `frames` (N = every, or the smallest
// that keeps the sheet to 16), as indices into `frames`.
std::vector<size_t> contactSheetPicks(size_t frames, int every);

}  // namespace rm::cli
