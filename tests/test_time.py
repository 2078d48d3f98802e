"""Fig. 4.1: solve_ivp (rtol = atol = 1e-10) from the steady state against the harmonic solution."""

import numpy as np
import pytest

from avglove import GEL_GLOVE, GLOVED, UNGLOVED, AvgloveError, time_domain_check


@pytest.fixture(scope="module", params=[UNGLOVED, GLOVED], ids=lambda m: m.name)
def check(request):
    return time_domain_check(request.param.assemble(GEL_GLOVE), omega_rad_s=40.0, Z_0=1.0, n_periods=10)


@pytest.mark.parametrize("dof", ["z_p", "z_f"])
def test_numerical_matches_analytical_over_ten_periods(check, dof):
    assert check.t_s[-1] == pytest.approx(10 * 2 * np.pi / 40.0)
    assert check.rtol == check.atol == 1e-10 and check.method == "RK45"
    error = check.relative_error(dof)
    assert error < 1e-6, f"{check.model.name} {dof}: max error / amplitude = {error:.3g}"


def test_the_check_can_fail(check):
    """A wrong steady state (5% off in amplitude) is far outside the tolerance."""
    numerical, analytical = check.dof("z_p")
    assert np.max(np.abs(numerical - 1.05 * analytical)) / np.max(np.abs(analytical)) > 1e-2


def test_columns_and_csv(check, tmp_path):
    columns = check.columns()
    assert list(columns)[:3] == ["t_s", "z_0_numerical", "z_0_analytical"]
    path = check.to_csv(tmp_path / "fig41.csv")
    assert path.read_text().count("\n") == check.t_s.size + 1


def test_rejects_batches_and_bad_settings():
    batch = GLOVED.assemble(GEL_GLOVE.replace(k_6=[1e5, 1e6]))
    with pytest.raises(AvgloveError, match="needs one design"):
        time_domain_check(batch)
    with pytest.raises(AvgloveError, match="omega_rad_s = -1.0 is not allowed"):
        time_domain_check(UNGLOVED.assemble(GEL_GLOVE), omega_rad_s=-1.0)
    with pytest.raises(AvgloveError, match="method = 'Euler'"):
        time_domain_check(UNGLOVED.assemble(GEL_GLOVE), method="Euler")
