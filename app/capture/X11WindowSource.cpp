// X11 window/rectangle capture with MIT-SHM and XGetImage fallback (X11WindowSource.h).
#include "capture/X11WindowSource.h"

#include <X11/Xatom.h>
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XShm.h>
#include <sys/ipc.h>
#include <sys/shm.h>

#if defined(__x86_64__)
#include <tmmintrin.h>
#endif

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <sstream>

#include "capture/X11Connection.h"
#include "core/Clock.h"
#include "core/Log.h"

namespace saccade::capture {

using core::ErrorCode;
using core::makeError;

// --- target parsing ------------------------------------------------------------------------------

core::Result<CaptureTarget> CaptureTarget::parseRect(const std::string& text) {
  CaptureTarget t;
  t.useRect = true;
  char c1 = 0, c2 = 0, c3 = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> t.x >> c1 >> t.y >> c2 >> t.width >> c3 >> t.height) || c1 != ',' || c2 != ',' || c3 != ',' ||
      (in >> extra) || t.width <= 0 || t.height <= 0 || t.x < 0 || t.y < 0)
    return makeError(ErrorCode::Usage, "--rect: expected X,Y,W,H in screen pixels (W,H > 0), got '" + text + "'");
  return t;
}

core::Result<unsigned long> CaptureTarget::parseWindowId(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long id = std::strtoul(text.c_str(), &end, 0);
  if (text.empty() || errno != 0 || *end != '\0' || id == 0)
    return makeError(ErrorCode::Usage, "--window-id: expected an X window id such as 0x400001, got '" + text + "'");
  return id;
}

// --- helpers -------------------------------------------------------------------------------------

namespace {

std::string windowTitle(Display* d, Window w) {
  // Xlib caches interned atoms per Display: no round trip after the first window.
  const Atom netWmName = XInternAtom(d, "_NET_WM_NAME", False), utf8 = XInternAtom(d, "UTF8_STRING", False);
  std::string title;
  Atom type = 0;
  int format = 0;
  unsigned long count = 0, after = 0;
  unsigned char* data = nullptr;
  if (XGetWindowProperty(d, w, netWmName, 0, 1024, False, utf8, &type, &format, &count, &after, &data) == Success &&
      data) {
    if (type == utf8 && format == 8) title.assign(reinterpret_cast<char*>(data), count);
    XFree(data);
  }
  if (title.empty()) {
    char* name = nullptr;
    if (XFetchName(d, w, &name) && name) {
      title = name;
      XFree(name);
    }
  }
  return title;
}

// Depth-first search of the window tree for a viewable window whose title contains `needle`.
Window findByTitle(Display* d, Window root, const std::string& needle, int& matches) {
  Window found = 0;
  std::function<void(Window)> visit = [&](Window w) {
    Window rootRet = 0, parent = 0, *children = nullptr;
    unsigned int n = 0;
    if (!XQueryTree(d, w, &rootRet, &parent, &children, &n)) return;
    for (unsigned int i = 0; i < n; ++i) {
      const Window c = children[i];
      XWindowAttributes a;
      if (XGetWindowAttributes(d, c, &a) && a.map_state == IsViewable && a.c_class == InputOutput &&
          windowTitle(d, c).find(needle) != std::string::npos) {
        ++matches;
        if (!found) found = c;
      }
      visit(c);
    }
    if (children) XFree(children);
  };
  X11ErrorTrap trap(d);  // windows may vanish during the walk
  visit(root);
  return found;
}

// RGBA8 from 32-bit little-endian BGRX pixels (0x00RRGGBB), `stride` bytes per source row. Returns
// the pixels with all of R, G, B >= 250 (saccade_percept::white_pixels), counted in the same pass:
// the live loop needs that count on every frame, and a second pass over 1.2 MB cost ~0.1 ms.
uint32_t bgrxToRgbaScalar(const uint8_t* src, int stride, int width, int height, uint8_t* dst) {
  uint32_t white = 0;
  for (int y = 0; y < height; ++y) {
    const uint8_t* s = src + static_cast<size_t>(y) * static_cast<size_t>(stride);
    uint8_t* o = dst + static_cast<size_t>(y) * static_cast<size_t>(width) * 4u;
    for (int x = 0; x < width; ++x) {
      uint32_t p;
      std::memcpy(&p, s + 4 * x, 4);
      const uint32_t q = 0xFF000000u | ((p & 0xFFu) << 16) | (p & 0xFF00u) | ((p >> 16) & 0xFFu);
      std::memcpy(o + 4 * x, &q, 4);
      white += (p & 0xFFu) >= 250 && ((p >> 8) & 0xFFu) >= 250 && ((p >> 16) & 0xFFu) >= 250;
    }
  }
  return white;
}

#if defined(__x86_64__)
// The same with one byte shuffle per 4 pixels: 0.074 ms vs 0.092 ms (-O3) for 960x320 here.
// The white count: a byte mask of channel >= 250 (max(v, 250) == v), the X byte forced on, and a
// 32-bit compare with all ones: five operations per 4 pixels in the conversion's loop.
__attribute__((target("ssse3"))) uint32_t bgrxToRgbaSsse3(const uint8_t* src, int stride, int width, int height,
                                                           uint8_t* dst) {
  const __m128i order = _mm_setr_epi8(2, 1, 0, 3, 6, 5, 4, 7, 10, 9, 8, 11, 14, 13, 12, 15);
  const __m128i alpha = _mm_set1_epi32(static_cast<int>(0xFF000000u));  // also the X byte of a BGRX pixel
  const __m128i level = _mm_set1_epi8(static_cast<char>(250)), ones = _mm_set1_epi32(-1);
  uint32_t white = 0;
  for (int y = 0; y < height; ++y) {
    const uint8_t* s = src + static_cast<size_t>(y) * static_cast<size_t>(stride);
    uint8_t* o = dst + static_cast<size_t>(y) * static_cast<size_t>(width) * 4u;
    __m128i count = _mm_setzero_si128();
    int x = 0;
    for (; x + 4 <= width; x += 4) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(s + 4 * x));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(o + 4 * x), _mm_or_si128(_mm_shuffle_epi8(v, order), alpha));
      const __m128i bright = _mm_or_si128(_mm_cmpeq_epi8(_mm_max_epu8(v, level), v), alpha);
      count = _mm_sub_epi32(count, _mm_cmpeq_epi32(bright, ones));  // a true lane is -1
    }
    alignas(16) uint32_t lanes[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(lanes), count);
    white += lanes[0] + lanes[1] + lanes[2] + lanes[3];
    if (x < width) white += bgrxToRgbaScalar(s + 4 * x, stride, width - x, 1, o + 4 * x);
  }
  return white;
}
#endif

uint32_t bgrxToRgba(const uint8_t* src, int stride, int width, int height, uint8_t* dst) {
#if defined(__x86_64__)
  static const bool ssse3 = __builtin_cpu_supports("ssse3");
  if (ssse3) return bgrxToRgbaSsse3(src, stride, width, height, dst);
#endif
  return bgrxToRgbaScalar(src, stride, width, height, dst);
}

}  // namespace

// --- state ---------------------------------------------------------------------------------------

struct X11WindowSource::State {
  X11Connection conn;
  Window drawable = 0;   // the target window, or the root for a rectangle
  bool isWindow = false;
  std::string title;
  Visual* visual = nullptr;
  int depth = 0;
  int x = 0, y = 0, width = 0, height = 0;  // the captured rectangle in drawable coordinates
  bool mapped = true;
  bool shmWanted = true;
  bool shm = false;
  XShmSegmentInfo shmInfo{};
  XImage* shmImage = nullptr;
  int64_t nextIndex = 0;
  std::string endText;
  X11WindowSource::Timing timing;
  uint32_t whitePixels = 0;  // of the last frame

  explicit State(X11Connection c) : conn(std::move(c)) {}
  Display* d() const { return conn.display(); }

  void freeShm() {
    if (!shmImage) return;
    XShmDetach(d(), &shmInfo);
    XDestroyImage(shmImage);  // the XShm destroy hook does not free the shared data
    shmdt(shmInfo.shmaddr);
    shmImage = nullptr;
  }

  // (Re)creates the SHM image for the current size; false leaves XGetImage in charge.
  bool allocShm() {
    freeShm();
    shmImage = XShmCreateImage(d(), visual, static_cast<unsigned>(depth), ZPixmap, nullptr, &shmInfo,
                               static_cast<unsigned>(width), static_cast<unsigned>(height));
    if (!shmImage) return false;
    shmInfo.shmid = shmget(IPC_PRIVATE, static_cast<size_t>(shmImage->bytes_per_line) * static_cast<size_t>(height),
                           IPC_CREAT | 0600);
    if (shmInfo.shmid < 0) {
      XDestroyImage(shmImage);
      shmImage = nullptr;
      return false;
    }
    shmInfo.shmaddr = shmImage->data = static_cast<char*>(shmat(shmInfo.shmid, nullptr, 0));
    shmInfo.readOnly = False;
    X11ErrorTrap trap(d());
    const bool attached = XShmAttach(d(), &shmInfo) && trap.sync() == 0;
    shmctl(shmInfo.shmid, IPC_RMID, nullptr);  // freed by the kernel once both sides detach, even after a crash
    if (!attached) {
      XDestroyImage(shmImage);
      shmdt(shmInfo.shmaddr);
      shmImage = nullptr;
      return false;
    }
    return true;
  }

  void end(std::string why) {
    if (endText.empty()) endText = std::move(why);
  }
  std::string name() const {
    return isWindow ? "window " + hexId(drawable) + (title.empty() ? "" : " '" + title + "'") : "screen rectangle";
  }

  // Applies pending ConfigureNotify/DestroyNotify/Map/Unmap events; no round trip when none.
  void pollEvents() {
    while (XPending(d()) > 0) {
      XEvent e;
      XNextEvent(d(), &e);
      if (e.xany.window != drawable) continue;
      switch (e.type) {
        case ConfigureNotify: width = e.xconfigure.width; height = e.xconfigure.height; break;
        case DestroyNotify: end(name() + " was closed"); break;
        case UnmapNotify: mapped = false; break;
        case MapNotify: mapped = true; break;
        default: break;
      }
    }
  }
};

X11WindowSource::X11WindowSource(std::unique_ptr<State> state) : m_state(std::move(state)) {}

X11WindowSource::~X11WindowSource() {
  if (!m_state->conn.broken()) m_state->freeShm();
}

core::Result<std::unique_ptr<X11WindowSource>> X11WindowSource::open(const CaptureTarget& target,
                                                                     const CaptureOptions& options) {
  auto conn = X11Connection::open(options.display);
  if (!conn) return conn.error();
  auto s = std::make_unique<State>(std::move(conn.value()));
  Display* d = s->d();
  const Window root = DefaultRootWindow(d);
  const std::string on = " on display " + s->conn.name();

  if (target.useRect) {
    s->drawable = root;
    XWindowAttributes ra;
    XGetWindowAttributes(d, root, &ra);
    if (target.x + target.width > ra.width || target.y + target.height > ra.height)
      return makeError(ErrorCode::BadInput, "--rect " + std::to_string(target.x) + "," + std::to_string(target.y) + "," +
                                                std::to_string(target.width) + "," + std::to_string(target.height) +
                                                " is not inside the " + std::to_string(ra.width) + "x" +
                                                std::to_string(ra.height) + " screen" + on);
    s->x = target.x; s->y = target.y; s->width = target.width; s->height = target.height;
    s->visual = ra.visual;
    s->depth = ra.depth;
  } else {
    Window w = target.windowId;
    if (!w) {
      int matches = 0;
      w = findByTitle(d, root, target.windowName, matches);
      if (!w) return makeError(ErrorCode::BadInput, "no visible window titled '*" + target.windowName + "*'" + on);
      if (matches > 1)
        core::logInfo(matches, " windows match '", target.windowName, "': capturing the first, ", hexId(w));
    }
    XWindowAttributes a;
    {
      X11ErrorTrap trap(d);
      // Select structure events first so a close right after this check is still seen.
      XSelectInput(d, w, StructureNotifyMask);
      if (!XGetWindowAttributes(d, w, &a) || trap.sync() != 0)
        return makeError(ErrorCode::BadInput, "no window " + hexId(w) + on);
    }
    if (a.map_state != IsViewable)
      return makeError(ErrorCode::BadInput, "window " + hexId(w) + " is not mapped (not visible)" + on);
    s->drawable = w;
    s->isWindow = true;
    s->title = windowTitle(d, w);
    s->width = a.width; s->height = a.height;
    s->visual = a.visual;
    s->depth = a.depth;
  }
  if (s->visual->c_class != TrueColor || s->visual->red_mask != 0xFF0000 || s->visual->green_mask != 0xFF00 ||
      s->visual->blue_mask != 0xFF || (s->depth != 24 && s->depth != 32) || ImageByteOrder(d) != LSBFirst)
    return makeError(ErrorCode::BadInput, s->name() + ": unsupported visual (need 24/32-bit TrueColor BGRX)" + on);

  s->shmWanted = options.useShm;
  if (s->shmWanted && XShmQueryExtension(d)) s->shm = s->allocShm();
  if (options.useShm && !s->shm) core::logInfo("MIT-SHM unavailable", on, ": capturing with XGetImage (slower)");
  return std::unique_ptr<X11WindowSource>(new X11WindowSource(std::move(s)));
}

core::Result<bool> X11WindowSource::next(core::Frame& out) {
  State& s = *m_state;
  if (!s.endText.empty()) return false;
  if (s.conn.broken()) {
    s.end("lost the connection to X display " + s.conn.name());
    return false;
  }
  const int oldW = s.width, oldH = s.height;
  if (s.isWindow) s.pollEvents();
  if (s.conn.broken()) s.end("lost the connection to X display " + s.conn.name());
  if (!s.endText.empty()) return false;
  if (!s.mapped) return makeError(ErrorCode::Runtime, s.name() + " is not mapped (minimised or hidden)");
  if (s.shm && (s.width != oldW || s.height != oldH || !s.shmImage)) s.shm = s.allocShm();

  X11ErrorTrap trap(s.d());
  XImage* image = nullptr;
  const int64_t t0 = core::monotonicNs();
  if (s.shm) {
    if (XShmGetImage(s.d(), s.drawable, s.shmImage, s.x, s.y, AllPlanes)) image = s.shmImage;
  } else {
    image = XGetImage(s.d(), s.drawable, s.x, s.y, static_cast<unsigned>(s.width), static_cast<unsigned>(s.height),
                      AllPlanes, ZPixmap);
  }
  const int64_t t1 = core::monotonicNs();
  if (!image) {
    if (s.conn.broken()) {
      s.end("lost the connection to X display " + s.conn.name());
      return false;
    }
    const int code = trap.code();
    if (code == BadWindow || code == BadDrawable) {
      s.end(s.name() + " was closed");
      return false;
    }
    if (s.isWindow) s.pollEvents();  // a resize or close may have raced the request
    if (!s.endText.empty()) return false;
    return makeError(ErrorCode::Runtime, s.name() + ": capture failed (" + trap.text() +
                                             (code == BadMatch ? ": window partly off-screen or unmapped" : "") + ")");
  }
  out.width = s.width;
  out.height = s.height;
  out.tCaptureNs = t0 + (t1 - t0) / 2;  // the server copied the pixels between request and reply
  out.index = s.nextIndex++;
  out.rgba.resize(static_cast<size_t>(s.width) * static_cast<size_t>(s.height) * 4u);
  const bool supported = image->bits_per_pixel == 32;
  if (supported)
    s.whitePixels = bgrxToRgba(reinterpret_cast<const uint8_t*>(image->data), image->bytes_per_line, s.width, s.height,
                               out.rgba.data());
  s.timing = {t1 - t0, core::monotonicNs() - t1};
  if (image != s.shmImage) XDestroyImage(image);
  if (!supported) {
    s.end(s.name() + ": unsupported pixel format (need 32 bits per pixel)");
    return false;
  }
  return true;
}

const std::string& X11WindowSource::endReason() const { return m_state->endText; }

std::string X11WindowSource::describe() const {
  const State& s = *m_state;
  return s.name() + " " + std::to_string(s.width) + "x" + std::to_string(s.height) + (s.shm ? " (XShm)" : " (XGetImage)");
}

std::string X11WindowSource::name() const { return m_state->name(); }
bool X11WindowSource::usingShm() const { return m_state->shm; }
X11WindowSource::Timing X11WindowSource::lastTiming() const { return m_state->timing; }
uint32_t X11WindowSource::lastWhitePixels() const { return m_state->whitePixels; }
unsigned long X11WindowSource::windowId() const { return m_state->drawable; }

}  // namespace saccade::capture
