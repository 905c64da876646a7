// write_png and contact_sheet: round trips, failures that keep earlier files, the grid and labels.
#include "comp/pictures.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace lpe::comp {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class PicturesTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        m_dir = fs::temp_directory_path() / (std::string("lpe_pictures_test_") + info->name());
        fs::remove_all(m_dir);
        fs::create_directories(m_dir);
    }
    void TearDown() override {
        fs::permissions(m_dir, fs::perms::owner_all, fs::perm_options::add);
        fs::remove_all(m_dir);
    }
    fs::path m_dir;
};

Rgb8Image gradient(int width, int height) {
    Rgb8Image image(width, height);
    for (std::size_t i = 0; i < image.rgb.size(); ++i) {
        image.rgb[i] = std::uint8_t((i * 37) % 256);
    }
    return image;
}

Rgb8Image solid(int width, int height, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    Rgb8Image image(width, height);
    for (std::size_t p = 0; p < image.rgb.size(); p += 3) {
        image.rgb[p] = r, image.rgb[p + 1] = g, image.rgb[p + 2] = b;
    }
    return image;
}

std::string contents(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::array<std::uint8_t, 3> pixel(const Rgb8Image& image, int x, int y) {
    const std::uint8_t* p = &image.rgb[3 * (std::size_t(y) * image.width + x)];
    return {p[0], p[1], p[2]};
}

// ---- write_png --------------------------------------------------------------------------------

TEST_F(PicturesTest, PngReadsBackAsTheSameBytes) {
    const Rgb8Image image = gradient(37, 23);
    const fs::path file = m_dir / "out.png";
    ASSERT_TRUE(write_png(file.string(), image).empty());

    auto in = OIIO::ImageInput::open(file.string());
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    EXPECT_EQ(spec.width, 37);
    EXPECT_EQ(spec.height, 23);
    ASSERT_EQ(spec.nchannels, 3);
    std::vector<std::uint8_t> read(image.rgb.size());
    ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, read.data()));
    EXPECT_EQ(read, image.rgb);
    // Only the finished file is left: the temporary one was renamed.
    EXPECT_EQ(std::distance(fs::directory_iterator(m_dir), fs::directory_iterator()), 1);
}

TEST_F(PicturesTest, PngBytesAreTheSameEveryTime) {
    const Rgb8Image image = gradient(64, 16);
    ASSERT_TRUE(write_png((m_dir / "a.png").string(), image).empty());
    ASSERT_TRUE(write_png((m_dir / "b.png").string(), image).empty());
    EXPECT_EQ(contents(m_dir / "a.png"), contents(m_dir / "b.png"));
}

TEST_F(PicturesTest, PngInAMissingDirectoryFailsNamingThePath) {
    const std::string path = (m_dir / "missing" / "out.png").string();
    std::vector<Diagnostic> errors = write_png(path, gradient(4, 4));
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors.front().kind, ErrorKind::BadFile);
    EXPECT_EQ(errors.front().message.rfind(path + ": ", 0), 0u) << errors.front().message;
}

TEST_F(PicturesTest, PngInAnUnwritableDirectoryKeepsTheEarlierFile) {
    const fs::path file = m_dir / "out.png";
    ASSERT_TRUE(write_png(file.string(), gradient(8, 8)).empty());
    const std::string earlier = contents(file);
    fs::permissions(m_dir, fs::perms::owner_read | fs::perms::owner_exec);
    if (access(m_dir.c_str(), W_OK) == 0) {
        GTEST_SKIP() << "permissions do not stop this user (root); see the next test";
    }
    std::vector<Diagnostic> errors = write_png(file.string(), gradient(16, 16));
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors.front().message.find(file.string()), std::string::npos);
    EXPECT_EQ(contents(file), earlier);
}

TEST_F(PicturesTest, PngThatCannotBeRenamedIntoPlaceLeavesNoPartialFile) {
    // A non-empty directory where the PNG should go: even root cannot rename a file over it.
    const fs::path target = m_dir / "taken.png";
    fs::create_directories(target);
    std::ofstream(target / "keep.txt") << "kept";
    std::vector<Diagnostic> errors = write_png(target.string(), gradient(8, 8));
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_NE(errors.front().message.find(target.string()), std::string::npos);
    EXPECT_EQ(contents(target / "keep.txt"), "kept");
    EXPECT_EQ(std::distance(fs::directory_iterator(m_dir), fs::directory_iterator()), 1);
}

TEST_F(PicturesTest, EmptyPictureIsNotWritten) {
    std::vector<Diagnostic> errors = write_png((m_dir / "empty.png").string(), Rgb8Image{});
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_FALSE(fs::exists(m_dir / "empty.png"));
}

// ---- contact_sheet ----------------------------------------------------------------------------

std::vector<ContactTile> tiles_of(int n, int width, int height) {
    std::vector<ContactTile> tiles;
    for (int i = 0; i < n; ++i) {
        tiles.push_back({"layer" + std::to_string(i), "C<RD>L", solid(width, height, 0, 0, 255)});
    }
    return tiles;
}

TEST(ContactSheetTest, DimensionsFollowTheGridRule) {
    const ContactSheetOptions options;  // 320 max, 160 min, gap 8, label 40
    // Five 100 × 50 tiles: ceil(sqrt(5)) = 3 columns, 2 rows, cells 160 wide.
    Expected<Rgb8Image> sheet = contact_sheet(tiles_of(5, 100, 50), options);
    ASSERT_TRUE(sheet.has_value()) << sheet.errors().front().message;
    EXPECT_EQ(sheet->width, 8 + 3 * (160 + 8));
    EXPECT_EQ(sheet->height, 8 + 2 * (50 + 40 + 8));

    // Four 640 × 360 tiles are scaled to 320 × 180, in 2 columns; explicit columns win.
    sheet = contact_sheet(tiles_of(4, 640, 360), options);
    ASSERT_TRUE(sheet.has_value());
    EXPECT_EQ(sheet->width, 8 + 2 * (320 + 8));
    EXPECT_EQ(sheet->height, 8 + 2 * (180 + 40 + 8));
    ContactSheetOptions one_row = options;
    one_row.columns = 4;
    sheet = contact_sheet(tiles_of(4, 640, 360), one_row);
    ASSERT_TRUE(sheet.has_value());
    EXPECT_EQ(sheet->width, 8 + 4 * (320 + 8));
    EXPECT_EQ(sheet->height, 8 + 1 * (180 + 40 + 8));

    sheet = contact_sheet({}, options);
    ASSERT_TRUE(sheet.has_value());
    EXPECT_EQ(sheet->width, 0);
}

TEST(ContactSheetTest, TilePixelsAppearAtTheirPlace) {
    // Tile 1 of 2 (second column) is red and large, so it is scaled 640 × 320 → 320 × 160.
    std::vector<ContactTile> tiles = tiles_of(2, 100, 50);
    tiles[1].image = solid(640, 320, 255, 0, 0);
    Expected<Rgb8Image> sheet = contact_sheet(tiles);
    ASSERT_TRUE(sheet.has_value());
    // Cells are 320 wide and the image area 160 high; tile 1 fills its cell's image area.
    const int cell_x = 8 + 320 + 8;
    for (int x : {cell_x, cell_x + 160, cell_x + 319}) {
        for (int y : {8, 8 + 80, 8 + 159}) {
            EXPECT_EQ(pixel(*sheet, x, y), (std::array<std::uint8_t, 3>{255, 0, 0}))
                << x << ", " << y;
        }
    }
    // Tile 0 (100 × 50, blue) is centred in its image area.
    EXPECT_EQ(pixel(*sheet, 8 + 110, 8 + 55), (std::array<std::uint8_t, 3>{0, 0, 255}));
    EXPECT_NE(pixel(*sheet, 8 + 109, 8 + 55), (std::array<std::uint8_t, 3>{0, 0, 255}));
}

TEST(ContactSheetTest, LabelBandShowsTheText) {
    Expected<Rgb8Image> sheet = contact_sheet(tiles_of(1, 200, 100));
    ASSERT_TRUE(sheet.has_value());
    const std::array<std::uint8_t, 3> band = pixel(*sheet, 8 + 199, 8 + 100 + 39);
    int text_pixels = 0, brightest = 0;
    for (int y = 8 + 100; y < 8 + 100 + 40; ++y) {
        for (int x = 8; x < 8 + 200; ++x) {
            const auto p = pixel(*sheet, x, y);
            text_pixels += p != band;
            brightest = std::max(brightest, int(p[0]));
        }
    }
    EXPECT_GT(text_pixels, 50);
    EXPECT_GT(brightest, 200);  // the title is near white on the dark grey band
}

TEST(ContactSheetTest, LongCaptionsStopShortOfTheCellEdge) {
    std::vector<ContactTile> tiles = tiles_of(1, 160, 80);
    tiles[0].caption = std::string(300, 'W');
    Expected<Rgb8Image> sheet = contact_sheet(tiles);
    ASSERT_TRUE(sheet.has_value());
    const std::array<std::uint8_t, 3> band = pixel(*sheet, 8, 8 + 80 + 39);
    // Uncut, the caption would run to the band's right edge; cut, it ends before the inset.
    for (int y = 8 + 80; y < 8 + 80 + 40; ++y) {
        for (int x = 8 + 160 - 4; x < 8 + 160; ++x) {
            EXPECT_EQ(pixel(*sheet, x, y), band) << x << ", " << y;
        }
    }
}

TEST(ContactSheetTest, SameTilesGiveTheSameBytes) {
    std::vector<ContactTile> tiles = tiles_of(3, 333, 211);
    tiles[2].caption = "C<RS>+ then a caption long enough to need cutting, with UTF-8: αβγ";
    Expected<Rgb8Image> a = contact_sheet(tiles), b = contact_sheet(tiles);
    ASSERT_TRUE(a.has_value() && b.has_value());
    EXPECT_EQ(a->rgb, b->rgb);
}

TEST(ContactSheetTest, UnicodeLabelsAreDrawnAndMissingGlyphsShownAsQuestionMarks) {
    // Labels are UTF-8: Greek (in DejaVu Sans) is drawn as itself, not as question marks; a
    // character the font lacks (U+4E2D, CJK) is drawn as '?'; a malformed byte as U+FFFD.
    std::vector<ContactTile> greek = tiles_of(1, 50, 50), marks = tiles_of(1, 50, 50),
                             cjk = tiles_of(1, 50, 50), bad = tiles_of(1, 50, 50);
    greek[0].title = "\u03b1\u03b2 layer", marks[0].title = "?? layer";
    cjk[0].title = "\u4e2d layer", bad[0].title = "\xff layer";
    Expected<Rgb8Image> a = contact_sheet(greek), b = contact_sheet(marks), c = contact_sheet(cjk),
                        d = contact_sheet(bad);
    ASSERT_TRUE(a.has_value() && b.has_value() && c.has_value() && d.has_value());
    EXPECT_NE(a->rgb, b->rgb);
    marks[0].title = "? layer";
    Expected<Rgb8Image> one_mark = contact_sheet(marks);
    ASSERT_TRUE(one_mark.has_value());
    EXPECT_EQ(c->rgb, one_mark->rgb);
    marks[0].title = "\ufffd layer";
    Expected<Rgb8Image> replacement = contact_sheet(marks);
    ASSERT_TRUE(replacement.has_value());
    EXPECT_EQ(d->rgb, replacement->rgb);
    // Each maximal ill-formed piece is one U+FFFD: a truncated sequence, an overlong form (two:
    // C0 is never a lead byte, 80 is a stray continuation), a code point past U+10FFFF.
    auto sheet_of = [&](const std::string& title) {
        std::vector<ContactTile> t = tiles_of(1, 50, 50);
        t[0].title = title;
        Expected<Rgb8Image> sheet = contact_sheet(t);
        EXPECT_TRUE(sheet.has_value());
        return sheet.has_value() ? sheet->rgb : std::vector<std::uint8_t>{};
    };
    EXPECT_EQ(sheet_of("\xe2\x82 layer"), sheet_of("\ufffd layer"));
    EXPECT_EQ(sheet_of("\xc0\x80 layer"), sheet_of("\ufffd\ufffd layer"));
    EXPECT_EQ(sheet_of("\xf4\x90\x80\x80 layer"), sheet_of("\ufffd\ufffd\ufffd\ufffd layer"));
    EXPECT_EQ(sheet_of("\xce\xb1 layer"), sheet_of("\u03b1 layer"));
}

TEST(ContactSheetTest, MissingFontsAreAnError) {
    ContactSheetOptions options;
    options.font_directory = "/nonexistent/fonts";
    Expected<Rgb8Image> sheet = contact_sheet(tiles_of(1, 10, 10), options);
    ASSERT_FALSE(sheet.has_value());
    EXPECT_EQ(sheet.errors().front().kind, ErrorKind::BadFile);
    EXPECT_NE(sheet.errors().front().message.find("/nonexistent/fonts"), std::string::npos);
}

}  // namespace
}  // namespace lpe::comp
