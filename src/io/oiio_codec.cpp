// The formats odibr does not read or write itself, through the OpenImageIO module
// (oiio_module.h), loaded once, on first use, from the folder libodibr was loaded from.

#include <dlfcn.h>

#include "image_codecs.h"
#include "io/oiio_module.h"
#include "odibr/error.h"

namespace odibr::codec {

namespace fs = std::filesystem;

namespace {

struct OiioModule {
    oiio_module::ReadFunction read = nullptr;
    oiio_module::WriteFunction write = nullptr;
    std::string error;  // why it could not be loaded
};

const OiioModule& oiioModule() {
    static const OiioModule module = [] {
        OiioModule m;
        Dl_info self{};
        fs::path path = oiio_module::kFileName;
        if (dladdr(reinterpret_cast<void*>(&readWithOiio), &self) && self.dli_fname) {
            const fs::path beside = fs::path(self.dli_fname).parent_path() / oiio_module::kFileName;
            if (fs::exists(beside)) path = beside;
        }
        // Never unloaded: the process may hold OpenImageIO's threads and caches until exit.
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = dlerror();
            m.error = std::string("OpenImageIO's module ") + oiio_module::kFileName +
                      " cannot be loaded (" + (why ? why : "unknown error") + ")";
            return m;
        }
        m.read =
            reinterpret_cast<oiio_module::ReadFunction>(dlsym(handle, oiio_module::kReadSymbol));
        m.write =
            reinterpret_cast<oiio_module::WriteFunction>(dlsym(handle, oiio_module::kWriteSymbol));
        if (!m.read || !m.write) m.error = std::string(oiio_module::kFileName) + " is incomplete";
        return m;
    }();
    return module;
}

}  // namespace

StoredImage readWithOiio(const fs::path& file, const std::string& field, const Accept& accept) {
    const OiioModule& module = oiioModule();
    if (!module.error.empty()) {
        throw Error(file.string(), field, "",
                    "cannot read image: neither PNG nor OpenEXR, and " + module.error);
    }
    StoredImage stored;
    ImageHeader seen;
    const std::string error = module.read(
        file.string(),
        [&](const ImageHeader& header, bool flat) {
            accept(header, flat);
            seen = header;
        },
        stored.channel_names, stored.image.pixels);
    if (!error.empty()) throw Error(file.string(), field, "", error);
    stored.image.width = seen.width;
    stored.image.height = seen.height;
    stored.image.channels = seen.channels;
    stored.bits = seen.bits;
    stored.is_float = seen.is_float;
    return stored;
}

void writeWithOiio(const fs::path& file, const fs::path& temporary, const Image& image,
                   SampleType type) {
    const OiioModule& module = oiioModule();
    if (!module.error.empty()) throw Error(file.string(), "", "", "no writer: " + module.error);
    const int bits = type == SampleType::Uint8 ? 8 : type == SampleType::Uint16 ? 16 : 32;
    const std::string error = module.write(file.string(), temporary.string(), image.width,
                                           image.height, image.channels, bits, image.pixels.data());
    if (!error.empty()) throw Error(file.string(), "", "", error);
}

}  // namespace odibr::codec
