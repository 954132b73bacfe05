// An RGBA8 image, top row first, and its PNG encoding (libpng).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace egompc::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row-major, top row first

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgba(static_cast<std::size_t>(w) * h * 4, 0) {}
  const std::uint8_t* pixel(int x, int y) const { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
  std::uint8_t* pixel(int x, int y) { return &rgba[(static_cast<std::size_t>(y) * width + x) * 4]; }
};

// The PNG carries a tEXt chunk "Software" = engine::version_string(): a figure says what made it.
// Throws engine::SystemError if libpng fails.
std::vector<std::uint8_t> encode_png(const Image&);
// Atomic: a temporary name in the same folder, then a rename. Throws engine::InputError.
void write_png(const Image&, const std::string& filename);

// The CPUs this thread may run on (its affinity mask, which taskset and a Slurm allocation set),
// at least 1; the machine's count where the mask cannot be read. Worker counts start from it.
int usable_cpus();

// PNG files encoded and written on worker threads while the caller draws the next frame:
// `egompc render --all`. At most `queue` images wait (memory stays bounded: each is w x h x 4
// bytes). The first error of a worker is thrown by the next write() or by finish(); files are
// written atomically (write_png), so a failed set leaves no half-written file.
class PngWriterPool {
public:
  // workers 0: one fewer than usable_cpus(), 1 to 8; queue 0: one more than the workers.
  explicit PngWriterPool(int workers = 0, int queue = 0);
  ~PngWriterPool();  // waits for the files in flight; errors then are dropped (call finish())
  PngWriterPool(const PngWriterPool&) = delete;
  PngWriterPool& operator=(const PngWriterPool&) = delete;
  void write(Image image, std::string filename);
  void finish();  // every file written, or the first error thrown

private:
  void work();
  void stop();
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::deque<std::pair<Image, std::string>> jobs_;
  std::size_t queue_ = 1, busy_ = 0;
  bool closing_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> threads_;
};

}  // namespace egompc::render
