// Reads a PNG with cairo (the library that writes our previews, and a reader
// independent of Chromium's encoder for the viewer screenshots) and prints
// its size and how many pixels lie near each given colour:
//   png_colour_count FILE TOLERANCE RRGGBB...   ->   WIDTH HEIGHT COUNT...
// TOLERANCE: the largest difference per channel, 0..255.
#include <cairo.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: png_colour_count FILE TOLERANCE RRGGBB...\n");
        return 2;
    }
    cairo_surface_t* s = cairo_image_surface_create_from_png(argv[1]);
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
        std::fprintf(stderr, "png_colour_count: %s: %s\n", argv[1],
                     cairo_status_to_string(cairo_surface_status(s)));
        return 1;
    }
    const int tolerance = std::atoi(argv[2]);
    std::vector<long> colours;
    for (int i = 3; i < argc; ++i) colours.push_back(std::strtol(argv[i], nullptr, 16));
    std::vector<long> counts(colours.size(), 0);
    cairo_surface_flush(s);
    const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            // ARGB32 / RGB24: one native-endian 32-bit word, 0xAARRGGBB.
            const unsigned px = *reinterpret_cast<const unsigned*>(data + y * stride + 4 * x);
            for (std::size_t c = 0; c < colours.size(); ++c) {
                bool near = true;
                for (int shift : {16, 8, 0})
                    near = near && std::abs(int((px >> shift) & 0xff) -
                                            int((colours[c] >> shift) & 0xff)) <= tolerance;
                counts[c] += near;
            }
        }
    std::printf("%d %d", w, h);
    for (long n : counts) std::printf(" %ld", n);
    std::printf("\n");
    cairo_surface_destroy(s);
    return 0;
}
