"""egompc: nonlinear MPC solved by Kriging-based global optimization (EGO), and views of how it works.

The C++ engine and renderer, with numpy arrays in and out; nothing here computes on its own.

    import egompc
    r = egompc.ego_minimize(f, lower, upper, options={"iterations": 20}, seed=1)
    m = egompc.fit_kriging(X, y, lower, upper, options={"length_scale_mode": "ml"})
    t = egompc.run(egompc.load_scene("scenes/fig8.json"))
    grids = t.slice(step=6)            # mean, sd, truth, ei on a grid, as numpy arrays
    rgb = t.render(step=6)             # the dashboard frame as an (h, w, 3) array
"""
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
    fit_kriging,
    kernels,
    load_scene,
    load_trace,
    run,
    scene_from_dict,
    simulate,
    version,
)
