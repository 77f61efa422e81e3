// The command line's option parsing: flag values to the library's enumerations, and the
// library's field names back to flags in errors.

#include <gtest/gtest.h>

#include "odibr/error.h"
#include "options.h"

namespace odibr::cli {
namespace {

// The flag and value a bad option's error names.
template <typename Parse>
std::pair<std::string, std::string> refusal(Parse&& parse, const std::string& text) {
    try {
        (void)parse(text);
    } catch (const Error& e) {
        return {e.field(), e.value()};
    }
    return {};
}

TEST(CliOptions, ParsesEnumerationsAndNamesTheFlagOfABadValue) {
    EXPECT_EQ(parseMethod("warp"), Method::Warp);
    EXPECT_EQ(parseFalloff("linear"), Falloff::Linear);
    EXPECT_EQ(parseRounding("four"), Rounding::Four);
    EXPECT_EQ(parseInpaint("depth"), Inpaint::Depth);
    using Refusal = std::pair<std::string, std::string>;
    EXPECT_EQ(refusal(parseMethod, "splat"), Refusal("--method", "splat"));
    EXPECT_EQ(refusal(parseFalloff, "box"), Refusal("--falloff", "box"));
    EXPECT_EQ(refusal(parseRounding, "bilinear"), Refusal("--rounding", "bilinear"));
    EXPECT_EQ(refusal(parseInpaint, "telea"), Refusal("--inpaint", "telea"));
}

TEST(CliOptions, ParsesMemorySizesInBinaryUnits) {
    EXPECT_EQ(parseMemorySize(""), 0u);
    EXPECT_EQ(parseMemorySize("4096"), 4096u);
    EXPECT_EQ(parseMemorySize("2K"), 2048u);
    EXPECT_EQ(parseMemorySize("1.5G"), std::size_t(1.5 * 1024 * 1024 * 1024));
    for (const std::string bad : {"-1G", "8T", "G", "nan", "0"}) {
        EXPECT_EQ(refusal(parseMemorySize, bad).first, "--max-memory") << bad;
    }
}

TEST(CliOptions, MapsLibraryFieldsToFlags) {
    EXPECT_EQ(flagOf("max_memory_bytes"), "--max-memory");
    EXPECT_EQ(flagOf("window.radius"), "--radius");
    EXPECT_EQ(flagOf("Focal"), "Focal");  // a camera file's key stays as it is
}

}  // namespace
}  // namespace odibr::cli
