#include "render/image.hpp"

#include <png.h>
#include <sched.h>

#include <algorithm>
#include <thread>

#include "engine/io/error.hpp"
#include "engine/io/json_io.hpp"
#include "engine/mpc/trace.hpp"

namespace egompc::render {

// libpng, at zlib level 1 with the "up" filter on every row: a dashboard frame encodes about six
// times faster than with stb_image_write's defaults (level 8, every filter tried on every row),
// and the file comes out smaller; the pixels are the same, PNG being lossless (README,
// "Measured"). stb_image_write's own knobs got no more than twice as fast.
std::vector<std::uint8_t> encode_png(const Image& img) {
  struct Sink {
    std::vector<std::uint8_t> bytes;
    std::string error;
  } sink;
  if (img.width <= 0 || img.height <= 0 || img.rgba.size() != static_cast<std::size_t>(img.width) * img.height * 4)
    throw engine::SystemError("encode_png: an image of " + std::to_string(img.width) + " x " + std::to_string(img.height) +
                              " pixels holds " + std::to_string(img.rgba.size()) + " bytes");
  png_structp png = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, &sink,
      [](png_structp p, png_const_charp message) {
        static_cast<Sink*>(png_get_error_ptr(p))->error = message;
        png_longjmp(p, 1);
      },
      [](png_structp, png_const_charp) {});
  if (!png) throw engine::SystemError("encode_png: libpng could not start (out of memory)");
  png_infop info = png_create_info_struct(png);
  // Everything that needs destroying exists before the setjmp; nothing with a destructor is made
  // between it and the longjmp that libpng's error handler takes.
  const std::string software = engine::version_string();
  std::vector<png_bytep> rows(static_cast<std::size_t>(img.height));
  for (int y = 0; y < img.height; ++y) rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(img.pixel(0, y));
  png_text text{};
  text.compression = PNG_TEXT_COMPRESSION_NONE;
  text.key = const_cast<png_charp>("Software");
  text.text = const_cast<png_charp>(software.c_str());
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw engine::SystemError("encode_png: " + (sink.error.empty() ? std::string("libpng failed") : sink.error));
  }
  png_set_write_fn(
      png, &sink,
      [](png_structp p, png_bytep data, png_size_t n) {
        auto* out = static_cast<Sink*>(png_get_io_ptr(p));
        out->bytes.insert(out->bytes.end(), data, data + n);
      },
      [](png_structp) {});
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width), static_cast<png_uint_32>(img.height), 8, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 1);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_text(png, info, &text, 1);  // right after IHDR: what drew it
  png_write_info(png, info);
  png_write_image(png, rows.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::move(sink.bytes);
}

void write_png(const Image& img, const std::string& filename) {
  const std::vector<std::uint8_t> png = encode_png(img);
  engine::write_file_atomically(filename, std::string(png.begin(), png.end()));
}

int usable_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

PngWriterPool::PngWriterPool(int workers, int queue) {
  if (workers <= 0) workers = std::clamp(usable_cpus() - 1, 1, 8);
  queue_ = static_cast<std::size_t>(queue > 0 ? queue : workers + 1);
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

PngWriterPool::~PngWriterPool() { stop(); }

void PngWriterPool::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  ready_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void PngWriterPool::write(Image image, std::string filename) {
  std::unique_lock<std::mutex> lock(mutex_);
  room_.wait(lock, [&] { return jobs_.size() < queue_ || error_; });
  if (error_) std::rethrow_exception(error_);
  jobs_.emplace_back(std::move(image), std::move(filename));
  lock.unlock();
  ready_.notify_one();
}

void PngWriterPool::finish() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    room_.wait(lock, [&] { return (jobs_.empty() && busy_ == 0) || error_; });
  }
  stop();
  if (error_) std::rethrow_exception(error_);
}

void PngWriterPool::work() {
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait(lock, [&] { return closing_ || !jobs_.empty(); });
    if (jobs_.empty() || error_) return;  // closing, or a failure: the rest is not written
    auto job = std::move(jobs_.front());
    jobs_.pop_front();
    ++busy_;
    lock.unlock();
    room_.notify_all();
    std::exception_ptr failed;
    try {
      write_png(job.first, job.second);
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    --busy_;
    if (failed && !error_) error_ = failed;
    lock.unlock();
    room_.notify_all();
  }
}

}  // namespace egompc::render
