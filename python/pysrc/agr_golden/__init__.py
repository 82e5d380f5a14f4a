# agr_golden: the extension module (agr_golden.agr_golden, built from python/src by maturin)
# with everything it defines at the package's top, and the cocotb helpers beside it
# (agr_golden.testbench, imported on its own: it needs cocotb).
from .agr_golden import *  # noqa: F401,F403
from .agr_golden import __doc__, __version__  # noqa: F401
