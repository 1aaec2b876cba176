"""`scene.render` is `render`'s figure; it shows inline through `_repr_png_`."""

import numpy as np
import vortex_apf as va


def test_repr_png_decodes_to_the_figure_render_writes(cli, tmp_path):
    out = tmp_path / "cli.png"
    cli.run(
        "--scene", "narrow-gap", "render", "--size", "320x240", "--modes",
        "conventional,vortex", "--layers", "+streamlines", "--out", str(out),
    )
    figure = va.Scene.builtin("narrow-gap").render(
        size=(320, 240), modes=["conventional", "vortex"], layers="+streamlines"
    )
    png = figure._repr_png_()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    pixels = va.Figure(png).to_numpy()
    assert pixels.shape == (240, 320, 4) and pixels.dtype == np.uint8
    np.testing.assert_array_equal(pixels, va.Figure(out.read_bytes()).to_numpy())
    assert figure.size == (320, 240)


def test_save_writes_the_png(tmp_path):
    figure = va.Scene.builtin("sarog").render(size=(160, 120), layers="heatmap,obstacles")
    path = tmp_path / "f.png"
    figure.save(path)
    assert path.read_bytes() == figure.png
    # Not one flat colour: a heatmap was drawn.
    assert len(np.unique(figure.to_numpy().reshape(-1, 4), axis=0)) > 20
