"""sagnac from Python: FOG gyro error models with NumPy in and out.

The functions mirror the ``sagnac`` command line::

    import sagnac
    spec = sagnac.check("spec/vg910q.yaml")           # or sagnac.Spec.from_str(text)
    d = spec.simulate("static_day", duration="1h")   # dict of 1-D arrays (sagnac sim's columns)
    rate_dps = np.degrees(d["u_v"] / spec.scale_factor_v_per_rad_s)
    r = sagnac.allan(rate_dps, rate=100.0)          # r.tau, r.dev, r.dev_lo, r.dev_hi
    fit = sagnac.identify(rate_dps, rate=100.0)      # Q, N, B, K, R; fit.to_yaml(spec)

Errors: a spec that does not check raises :class:`SpecError` (its message is the rendered
diagnostic, ``.diagnostics`` the data); bad arrays raise ``ValueError`` (2-D, NaN/inf) or
``TypeError`` (not real numbers). Campaigns on a cluster: :mod:`sagnac.dask`.
"""

from ._sagnac import *  # noqa: F401,F403
from ._sagnac import __version__  # noqa: F401

__all__ = [n for n in dir() if not n.startswith("_")]
