"""The particle raster of the animations: squares of the right size at the
right pixels, later particles over earlier ones, pasted pixel for pixel."""

import numpy as np
import pytest

from parsph.plotting import paint_squares, paste_raster, square_pixels

# 100 x 50 pixels over 10 x 5 m: 10 pixels per metre, pixel (row j, column i)
# covers x in [i, i + 1) / 10 and y in [j, j + 1) / 10
EXTENT = (0.0, 10.0, 0.0, 5.0)
SHAPE = (50, 100)
RED, GREEN, BLUE = (255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 255)


def painted(image):
    return image[..., 3] > 0


def test_square_side_is_the_spacing_rounded_up():
    assert square_pixels(0.3, EXTENT, 100) == 3       # 3.0 pixels
    assert square_pixels(0.14, EXTENT, 100) == 2      # 1.4 pixels
    assert square_pixels(0.01, EXTENT, 100) == 1      # 0.1 pixels: at least one
    assert square_pixels(0.25, EXTENT, 200) == 5      # 5.0 pixels


def test_squares_at_known_pixels_later_ones_on_top():
    # A centred on pixel column 20.5 (x = 2.05) and row 10.5 (y = 1.05): a 3-pixel
    # square covers columns 19-21 and rows 9-11; B one pixel right, covers 20-22;
    # C at the top-right corner, only its part inside the image; D not finite
    pos = np.array([[2.05, 1.05], [2.15, 1.05], [9.99, 4.99], [np.nan, 1.0]])
    rgba = np.array([RED, GREEN, BLUE, RED], dtype=np.uint8)
    image = paint_squares(pos, rgba, EXTENT, SHAPE, 3)
    assert image.shape == (50, 100, 4) and image.dtype == np.uint8
    assert (image[9:12, 19] == RED).all()
    assert (image[9:12, 20:23] == GREEN).all()       # B drawn after A: on top
    assert (image[48:50, 98:100] == BLUE).all()
    assert painted(image).sum() == 3 + 9 + 4          # nothing else painted
    # the other order: A on top of B where they overlap
    image = paint_squares(pos[[1, 0]], rgba[[1, 0]], EXTENT, SHAPE, 3)
    assert (image[9:12, 19:22] == RED).all()
    assert (image[9:12, 22] == GREEN).all()
    assert painted(image).sum() == 12


def test_square_width_and_centre():
    # x = 5.0, y = 2.5 is pixel corner (50, 25): a 4-pixel square spans columns
    # 48-51 and rows 23-26, centred on it; a 1-pixel one is the pixel it falls in
    for side, cols, rows in [(4, range(48, 52), range(23, 27)), (1, [50], [25]),
                             (2, [49, 50], [24, 25])]:
        image = paint_squares(np.array([[5.0, 2.5]]), np.array([BLUE], dtype=np.uint8),
                              EXTENT, SHAPE, side)
        js, is_ = np.nonzero(painted(image))
        assert sorted(set(is_)) == list(cols) and sorted(set(js)) == list(rows)
        assert len(js) == side * side


def test_random_points_against_a_point_by_point_painting():
    rng = np.random.default_rng(3)
    rows, cols = 30, 40
    extent = (-1.0, 3.0, 2.0, 5.0)          # 10 pixels per unit both ways
    pos = np.column_stack([rng.uniform(-1.3, 3.3, 400), rng.uniform(1.7, 5.3, 400)])
    rgba = rng.integers(1, 256, (400, 4)).astype(np.uint8)
    centre_x = (np.arange(cols) + 0.5) / 10.0 + extent[0]
    centre_y = (np.arange(rows) + 0.5) / 10.0 + extent[2]
    for side in (1, 2, 3, 4):
        # a pixel is a point's when its centre lies inside the point's square
        expected = np.zeros((rows, cols, 4), dtype=np.uint8)
        half = 0.5 * side / 10.0
        for p, colour in zip(pos, rgba):
            inside = ((np.abs(centre_y - p[1]) < half)[:, None]
                      & (np.abs(centre_x - p[0]) < half)[None, :])
            expected[inside] = colour
        np.testing.assert_array_equal(paint_squares(pos, rgba, extent, (rows, cols), side),
                                      expected)


def test_paste_puts_raster_pixels_on_figure_pixels():
    raster = paint_squares(np.array([[2.05, 1.05]]), np.array([RED], dtype=np.uint8),
                           EXTENT, SHAPE, 3)
    pixels = np.full((60, 120, 4), 9, dtype=np.uint8)
    paste_raster(pixels, raster, 7, 3)
    # raster row 0 sits 3 rows above the bottom (buffer row 56), column 0 at 7:
    # raster rows 9-11 are buffer rows 45-47, columns 19-21 are 26-28
    assert (pixels[45:48, 26:29] == RED).all()
    untouched = np.ones((60, 120), dtype=bool)
    untouched[45:48, 26:29] = False
    assert (pixels[untouched] == 9).all()             # transparent pixels leave it be
    # partly off the figure: only what lands on it is copied
    pixels[:] = 9
    paste_raster(pixels, raster, -20, 50)              # rows 9-11 -> -2..0, cols -1..1
    assert (pixels[0, 0:2] == RED).all()
    assert (pixels != 9).any(axis=2).sum() == 2


@pytest.mark.parametrize("side", [1, 3])
def test_points_off_the_image_paint_nothing(side):
    pos = np.array([[-1.0, 1.0], [11.0, 1.0], [5.0, -1.0], [5.0, 6.0]])
    image = paint_squares(pos, np.array([RED] * 4, dtype=np.uint8), EXTENT, SHAPE, side)
    assert not painted(image).any()
