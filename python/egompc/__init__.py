"""egompc: nonlinear MPC solved by Kriging-based global optimization (EGO), and views of how it works.

The C++ engine and renderer, with numpy arrays in and out; nothing here computes on its own.

    import egompc
    r = egompc.ego_minimize(f, lower, upper, options={"iterations": 20}, seed=1)
    m = egompc.fit_kriging(X, y, lower, upper, options={"length_scale_mode": "ml"})
    t = egompc.run(egompc.load_scene("scenes/fig8.json"))
    grids = t.slice(step=6)            # mean, sd, truth, ei on a grid, as numpy arrays
    frame = t.render(step=6)           # the dashboard as an (h, w, 3) array; Jupyter shows it

Bad input raises egompc.InputError (a ValueError) naming the argument, the field or the callback,
what was expected and what was found; a numerical failure of ours raises egompc.NumericalError.
"""
import numpy as _np

from ._egompc import (  # noqa: F401
    EgoIteration,
    InputError,
    KrigingModel,
    NumericalError,
    Scene,
    SolveResult,
    Trace,
    TraceStep,
    __version__,
    ego_minimize,
    encode_png,
    fit_kriging,
    kernels,
    load_scene,
    load_trace,
    run,
    scene_from_dict,
    simulate,
    version,
)


class Frame(_np.ndarray):
    """A rendered frame: an (height, width, 3) uint8 numpy array that Jupyter shows as a picture.

    Everything numpy does with an array works on it (slicing gives plain arrays back where the
    shape is no longer a picture's); ``_repr_png_`` encodes it with egompc's own PNG encoder.
    """

    def _repr_png_(self):
        """The frame as PNG bytes, for IPython's rich display."""
        if self.ndim != 3 or self.shape[2] not in (3, 4):
            return None
        return encode_png(_np.asarray(self))


_render = Trace.render


def _render_frame(self, *args, **kwargs):
    return _render(self, *args, **kwargs).view(Frame)


_render_frame.__doc__ = _render.__doc__
_render_frame.__name__ = "render"
Trace.render = _render_frame

__all__ = [
    "EgoIteration", "Frame", "InputError", "KrigingModel", "NumericalError", "Scene", "SolveResult", "Trace",
    "TraceStep", "__version__", "ego_minimize", "encode_png", "fit_kriging", "kernels", "load_scene", "load_trace",
    "run", "scene_from_dict", "simulate", "version",
]
