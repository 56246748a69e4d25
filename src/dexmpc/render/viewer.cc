#include "dexmpc/render/viewer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <GLFW/glfw3.h>

#include "dexmpc/render/png_writer.h"
#include "dexmpc/render/render_error.h"
#include "dexmpc/render/viewer_source.h"

namespace dexmpc {
namespace {

constexpr double kDoubleClickSeconds = 0.3;

Viewer* Self(GLFWwindow* window) { return static_cast<Viewer*>(glfwGetWindowUserPointer(window)); }

}  // namespace

template <typename F>
void Viewer::Guarded(F&& f) {
  if (pending_error_) return;
  try {
    f();
  } catch (...) {
    pending_error_ = std::current_exception();
  }
}

Viewer::Viewer(ViewerSource* source, const ViewerSettings& settings)
    : source_(source),
      settings_(settings),
      model_(source ? source->model() : nullptr),
      paused_(settings.start_paused) {
  InstallErrorHandler();
  if (!model_ || !source->data()) throw RenderError("Viewer: the source has no model or data");
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  ApplyCamera(settings.camera, &camera_);
  mjv_defaultOption(&option_);
  mjv_defaultPerturb(&perturb_);
  try {
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_SAMPLES, std::max(0, settings.samples));
    window_ =
        glfwCreateWindow(settings.width, settings.height, settings.title.c_str(), nullptr, nullptr);
    if (!window_ && settings.samples > 0) {
      GlfwLibrary::TakeLastError();
      glfwWindowHint(GLFW_SAMPLES, 0);
      window_ = glfwCreateWindow(settings.width, settings.height, settings.title.c_str(), nullptr,
                                 nullptr);
    }
    if (!window_) {
      throw RenderError("Viewer: cannot open a window with an OpenGL context (" +
                        GlfwLibrary::TakeLastError() + "); " + kDisplayHint);
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(settings.vsync ? 1 : 0);
    mjv_makeScene(model_, &scene_, settings.max_geoms);
    if (!settings.shadows) scene_.flags[mjRND_SHADOW] = 0;
    try {
      mjr_makeContext(model_, &context_, mjFONTSCALE_150);
    } catch (const std::runtime_error& e) {
      throw RenderError(std::string("Viewer: cannot create MuJoCo's OpenGL context (") + e.what() +
                        ")");
    }
    mjr_setBuffer(mjFB_WINDOW, &context_);

    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int mods) {
      Self(w)->OnKey(key, action, mods);
    });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int mods) {
      double x, y;
      glfwGetCursorPos(w, &x, &y);
      Self(w)->OnMouseButton(button, action, mods, x, y);
    });
    glfwSetCursorPosCallback(window_,
                             [](GLFWwindow* w, double x, double y) { Self(w)->OnMouseMove(x, y); });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { Self(w)->OnScroll(dy); });
  } catch (...) {
    Free();
    throw;
  }
  view_ = MakeData(model_);
  mj_copyData(view_.get(), model_, source->data());
  last_time_ = glfwGetTime();
}

Viewer::~Viewer() { Free(); }

void Viewer::Free() {
  mjv_freeScene(&scene_);
  if (window_) {
    glfwMakeContextCurrent(window_);
    mjr_freeContext(&context_);
    glfwMakeContextCurrent(nullptr);
    glfwDestroyWindow(window_);
    window_ = nullptr;
  }
}

int Viewer::Run() {
  while (Frame()) {
  }
  if (!settings_.screenshot.empty()) Screenshot(settings_.screenshot);
  return frames_;
}

bool Viewer::Frame() {
  glfwPollEvents();
  if (pending_error_) std::rethrow_exception(std::exchange(pending_error_, nullptr));
  if (quit_ || glfwWindowShouldClose(window_)) return false;

  const double now = glfwGetTime();
  const double wall = now - last_time_;
  last_time_ = now;
  // frames per second over windows of at least half a second (the first: from the first frame)
  if (frames_ == 0) {
    fps_window_start_ = now;
    fps_window_frames_ = 0;
  } else if (now > fps_window_start_) {
    const double elapsed = now - fps_window_start_;
    if (elapsed >= 0.5 || fps_ == 0) fps_ = (frames_ - fps_window_frames_) / elapsed;
    if (elapsed >= 0.5) {
      fps_window_start_ = now;
      fps_window_frames_ = frames_;
    }
  }

  source_->ApplyPerturbation(perturb_);
  if (!paused_) {
    source_->Advance(std::min(wall * settings_.realtime_factor, settings_.max_advance));
    step_requests_ = 0;
  } else {
    for (; step_requests_ > 0; --step_requests_) source_->Advance(model_->opt.timestep);
  }
  mj_copyData(view_.get(), model_, source_->data());
  mjv_updateScene(model_, view_.get(), &option_, &perturb_, &camera_, mjCAT_ALL, &scene_);
  source_->AddPlanTrace(&scene_);

  glfwMakeContextCurrent(window_);
  Draw();
  glfwSwapBuffers(window_);
  ++frames_;
  return !(settings_.max_frames > 0 && frames_ >= settings_.max_frames);
}

void Viewer::Draw() {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  if (width <= 0 || height <= 0) return;  // minimised
  const mjrRect viewport = {0, 0, width, height};
  mjr_setBuffer(mjFB_WINDOW, &context_);
  mjr_render(viewport, &scene_, &context_);

  // the source's overlay: "name<TAB>value" lines in two columns
  overlay_ = source_->Overlay();
  names_.clear();
  values_.clear();
  for (size_t at = 0; at < overlay_.size();) {
    size_t end = overlay_.find('\n', at);
    if (end == std::string::npos) end = overlay_.size();
    const size_t tab = overlay_.find('\t', at);
    if (!names_.empty()) {
      names_ += '\n';
      values_ += '\n';
    }
    if (tab < end) {
      names_.append(overlay_, at, tab - at);
      values_.append(overlay_, tab + 1, end - tab - 1);
    } else {
      names_.append(overlay_, at, end - at);
      values_ += ' ';
    }
    at = end + 1;
  }
  if (!names_.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, names_.c_str(), values_.c_str(),
                &context_);
  }

  char values[160];
  std::snprintf(values, sizeof(values), "%s\n%.3f s\n%.1f\n%s", paused_ ? "paused" : "running",
                view_->time, fps_,
                perturb_.select > 0 ? mj_id2name(model_, mjOBJ_BODY, perturb_.select)
                                          ? mj_id2name(model_, mjOBJ_BODY, perturb_.select)
                                          : "(unnamed)"
                                    : "none");
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, "State\nTime\nFPS\nSelected", values,
              &context_);
}

void Viewer::Screenshot(const std::string& path) {
  glfwMakeContextCurrent(window_);
  if (frames_ == 0) {
    mj_copyData(view_.get(), model_, source_->data());
    mjv_updateScene(model_, view_.get(), &option_, &perturb_, &camera_, mjCAT_ALL, &scene_);
    source_->AddPlanTrace(&scene_);
  }
  Draw();  // the last frame's scene, into the back buffer
  int width = 0, height = 0;
  glfwGetFramebufferSize(window_, &width, &height);
  if (width <= 0 || height <= 0) throw RenderError("Viewer: no framebuffer to save (minimised)");
  const size_t row = static_cast<size_t>(3) * width;
  pixels_.resize(row * height);
  flipped_.resize(row * height);
  mjr_readPixels(pixels_.data(), nullptr, {0, 0, width, height}, &context_);
  for (int r = 0; r < height; ++r) {
    std::memcpy(flipped_.data() + r * row, pixels_.data() + (height - 1 - r) * row, row);
  }
  WritePng(path, flipped_.data(), width, height);
}

void Viewer::OnKey(int key, int action, int mods) {
  if (action == GLFW_RELEASE) return;
  const bool press = action == GLFW_PRESS;
  const double step = settings_.target_step;
  Guarded([&] {
    switch (key) {
      case GLFW_KEY_ESCAPE:
        quit_ = true;
        break;
      case GLFW_KEY_SPACE:
        if (press) paused_ = !paused_;
        break;
      case GLFW_KEY_BACKSPACE:
        if (press) {
          source_->Reset();
          perturb_.select = 0;
          perturb_.skinselect = -1;
          perturb_.active = 0;
        }
        break;
      case GLFW_KEY_RIGHT:
        if (paused_ && !(mods & GLFW_MOD_SHIFT)) {
          ++step_requests_;
        } else {
          source_->MoveTarget(step, 0, 0);
        }
        break;
      case GLFW_KEY_LEFT:
        source_->MoveTarget(-step, 0, 0);
        break;
      case GLFW_KEY_UP:
        source_->MoveTarget(0, step, 0);
        break;
      case GLFW_KEY_DOWN:
        source_->MoveTarget(0, -step, 0);
        break;
      case GLFW_KEY_PAGE_UP:
        source_->MoveTarget(0, 0, step);
        break;
      case GLFW_KEY_PAGE_DOWN:
        source_->MoveTarget(0, 0, -step);
        break;
      default:
        break;
    }
  });
}

void Viewer::OnMouseButton(int button, int action, int mods, double x, double y) {
  const bool pressed = action == GLFW_PRESS;
  if (button == GLFW_MOUSE_BUTTON_LEFT) button_left_ = pressed;
  if (button == GLFW_MOUSE_BUTTON_RIGHT) button_right_ = pressed;
  if (button == GLFW_MOUSE_BUTTON_MIDDLE) button_middle_ = pressed;
  last_x_ = x;
  last_y_ = y;
  if (!pressed) {
    perturb_.active = 0;
    return;
  }
  button_mods_ = mods;
  Guarded([&] {
    const double now = glfwGetTime();
    if (button == last_click_button_ && now - last_click_time_ < kDoubleClickSeconds) {
      Select(button, x, y);
      last_click_button_ = -1;
      return;
    }
    last_click_button_ = button;
    last_click_time_ = now;
    if ((mods & GLFW_MOD_CONTROL) && perturb_.select > 0) {
      if (perturb_.active == 0) mjv_initPerturb(model_, view_.get(), &scene_, &perturb_);
      perturb_.active = button == GLFW_MOUSE_BUTTON_RIGHT ? mjPERT_TRANSLATE : mjPERT_ROTATE;
    }
  });
}

void Viewer::OnMouseMove(double x, double y) {
  const double dx = x - last_x_;
  const double dy = y - last_y_;
  last_x_ = x;
  last_y_ = y;
  if (!button_left_ && !button_right_ && !button_middle_) return;
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  if (height <= 0) return;
  const bool shift = button_mods_ & GLFW_MOD_SHIFT;
  mjtMouse action = mjMOUSE_ZOOM;
  if (button_right_) {
    action = shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V;
  } else if (button_left_) {
    action = shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V;
  }
  Guarded([&] {
    if (perturb_.active && perturb_.select > 0) {
      mjv_movePerturb(model_, view_.get(), action, dx / height, dy / height, &scene_, &perturb_);
    } else {
      mjv_moveCamera(model_, action, dx / height, dy / height, &scene_, &camera_);
    }
  });
}

void Viewer::OnScroll(double dy) {
  Guarded([&] { mjv_moveCamera(model_, mjMOUSE_ZOOM, 0, -0.05 * dy, &scene_, &camera_); });
}

void Viewer::Select(int button, double x, double y) {
  int width = 0, height = 0;
  glfwGetWindowSize(window_, &width, &height);
  if (width <= 0 || height <= 0) return;
  mjtNum point[3];
  int geom = -1, skin = -1;
  const int body = mjv_select(model_, view_.get(), &option_, static_cast<mjtNum>(width) / height,
                              x / width, (height - y) / height, &scene_, point, &geom, &skin);
  if (button == GLFW_MOUSE_BUTTON_RIGHT) {
    if (body >= 0) mju_copy3(camera_.lookat, point);
    return;
  }
  perturb_.active = 0;
  if (body > 0) {
    perturb_.select = body;
    perturb_.skinselect = skin;
    // the grabbed point, in the body's frame
    mjtNum offset[3];
    mju_sub3(offset, point, view_->xpos + 3 * body);
    mju_mulMatTVec(perturb_.localpos, view_->xmat + 9 * body, offset, 3, 3);
  } else {
    perturb_.select = 0;
    perturb_.skinselect = -1;
  }
}

}  // namespace dexmpc
