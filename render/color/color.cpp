#include "render/color/color.h"

#include <OpenColorIO/OpenColorIO.h>

#include <stdexcept>

#include "base/data_path.h"

namespace OCIO = OCIO_NAMESPACE;

namespace mien::render {

struct DisplayProcessor::Impl {
  OCIO::ConstCPUProcessorRcPtr cpu;
};

struct ColorConfig::Impl {
  OCIO::ConstConfigRcPtr config;
  std::filesystem::path file;
};

void DisplayProcessor::apply(float* rgb, std::size_t pixel_count) const {
  if (!impl_) throw std::logic_error("DisplayProcessor: not initialised");
  if (pixel_count == 0) return;
  OCIO::PackedImageDesc desc(rgb, static_cast<long>(pixel_count), 1, 3);
  impl_->cpu->apply(desc);
}

bool DisplayProcessor::identity() const {
  if (!impl_) throw std::logic_error("DisplayProcessor: not initialised");
  return impl_->cpu->isNoOp();
}

ColorConfig::ColorConfig(const std::filesystem::path& config_file) {
  auto impl = std::make_shared<Impl>();
  impl->file = config_file;
  try {
    impl->config = OCIO::Config::CreateFromFile(config_file.string().c_str());
    impl->config->validate();
  } catch (const OCIO::Exception& e) {
    throw std::runtime_error("OCIO config " + config_file.string() + ": " + e.what());
  }
  impl_ = std::move(impl);
}

std::filesystem::path ColorConfig::default_path() { return data_path("looks/config.ocio"); }

std::string ColorConfig::working_space() const {
  auto cs = impl_->config->getColorSpace(OCIO::ROLE_SCENE_LINEAR);
  if (!cs) throw std::runtime_error(impl_->file.string() + ": no scene_linear role");
  return cs->getName();
}

std::vector<std::string> ColorConfig::displays() const {
  std::vector<std::string> out;
  for (int i = 0; i < impl_->config->getNumDisplays(); ++i)
    out.emplace_back(impl_->config->getDisplay(i));
  return out;
}

std::vector<std::string> ColorConfig::views(const std::string& display) const {
  std::vector<std::string> out;
  for (int i = 0; i < impl_->config->getNumViews(display.c_str()); ++i)
    out.emplace_back(impl_->config->getView(display.c_str(), i));
  return out;
}

DisplayProcessor ColorConfig::display_processor(const std::string& display,
                                                const std::string& view) const {
  DisplayProcessor p;
  try {
    auto proc = impl_->config->getProcessor(working_space().c_str(), display.c_str(), view.c_str(),
                                            OCIO::TRANSFORM_DIR_FORWARD);
    p.impl_ = std::make_shared<DisplayProcessor::Impl>(
        DisplayProcessor::Impl{proc->getDefaultCPUProcessor()});
  } catch (const OCIO::Exception& e) {
    throw std::runtime_error(impl_->file.string() + ": display '" + display + "' view '" + view +
                             "': " + e.what());
  }
  return p;
}

DisplayProcessor ColorConfig::colorspace_processor(const std::string& to_space) const {
  DisplayProcessor p;
  try {
    auto proc = impl_->config->getProcessor(working_space().c_str(), to_space.c_str());
    p.impl_ = std::make_shared<DisplayProcessor::Impl>(
        DisplayProcessor::Impl{proc->getDefaultCPUProcessor()});
  } catch (const OCIO::Exception& e) {
    throw std::runtime_error(impl_->file.string() + ": colour space '" + to_space +
                             "': " + e.what());
  }
  return p;
}

DisplayProcessor ColorConfig::to_working_processor(const std::string& from_space) const {
  DisplayProcessor p;
  try {
    auto proc = impl_->config->getProcessor(from_space.c_str(), working_space().c_str());
    p.impl_ = std::make_shared<DisplayProcessor::Impl>(DisplayProcessor::Impl{proc->getDefaultCPUProcessor()});
  } catch (const OCIO::Exception& e) {
    throw std::runtime_error(impl_->file.string() + ": colour space '" + from_space + "': " + e.what());
  }
  return p;
}

}  // namespace mien::render
