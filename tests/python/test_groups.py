"""The Python groups against their definitions: Exp the matrix exponential
of hat, Exp and Log inverse to each other, Inverse and composition, the
adjoint identity X Exp(xi) X^-1 = Exp(Ad(X) xi), hat/vee, and the left and
right Jacobians against central differences, at random tangents (near zero
and near pi included), for every group; the batch functions equal to the
element-wise ones; bad storage raises."""
import numpy as np
import pytest
import scipy.linalg

import lieslam

GROUPS = [lieslam.SO2, lieslam.SE2, lieslam.SO3, lieslam.SE3, lieslam.SE23,
          lieslam.ExtendedPoseBias]


def vec(a):
    """numpy maps SO(2)'s 1-vectors to 1 x 1 arrays: compare them flat."""
    return np.asarray(a).reshape(-1)


def random_tangents(group, rng):
    """A generic tangent, one near zero and one with rotation near pi."""
    generic = rng.normal(size=group.dof)
    small = 1e-7 * rng.normal(size=group.dof)
    near_pi = rng.normal(size=group.dof)
    rot = 1 if group in (lieslam.SO2, lieslam.SE2) else 3
    axis = rng.normal(size=rot)
    near_pi[:rot] = (np.pi - 1e-3) * axis / np.linalg.norm(axis)
    return [generic, small, near_pi]


@pytest.mark.parametrize("group", GROUPS, ids=lambda g: g.__name__)
def test_exp_log_inverse_compose_adjoint(group):
    rng = np.random.default_rng(7)
    for xi in random_tangents(group, rng):
        x = group.exp(xi)
        # Exp is the matrix exponential of the algebra element; scipy's
        # Pade approximant agrees to about 1e-13 at these sizes.
        np.testing.assert_allclose(x.matrix(), scipy.linalg.expm(group.hat(xi)),
                                   atol=1e-10)
        # Log(Exp(xi)) = xi for |phi| < pi; round-off 1e-12 at these sizes,
        # 1e-9 near pi where Log divides by sin(|phi|) ~ 1e-3.
        np.testing.assert_allclose(vec(x.log()), xi, atol=1e-9)
        identity = (x @ x.inverse()).matrix()
        np.testing.assert_allclose(identity, np.eye(identity.shape[0]),
                                   atol=1e-12)
        y = group.exp(rng.normal(size=group.dof))
        np.testing.assert_allclose((x @ y).matrix(), x.matrix() @ y.matrix(),
                                   atol=1e-12)
        eta = 0.3 * rng.normal(size=group.dof)
        lhs = (x @ group.exp(eta) @ x.inverse()).matrix()
        rhs = group.exp(vec(np.asarray(x.adjoint()) @ eta)).matrix()
        np.testing.assert_allclose(lhs, rhs, atol=1e-10)
        np.testing.assert_allclose(vec(group.vee(group.hat(xi))), xi, atol=1e-15)


@pytest.mark.parametrize("group", GROUPS, ids=lambda g: g.__name__)
def test_jacobians_against_central_differences(group):
    # Exp(xi + d) = Exp(Jl d) Exp(xi) = Exp(xi) Exp(Jr d) to first order; the
    # step 1e-6 leaves a truncation of about 1e-12 and round-off of about
    # 1e-10 in the differences (measured: at most 5e-10 over the six groups,
    # 1e-3 of rotation from pi included), so 1e-7 is a safe bound.
    rng = np.random.default_rng(11)
    h = 1e-6
    for xi in random_tangents(group, rng):
        x = group.exp(xi)
        jl = np.zeros((group.dof, group.dof))
        jr = np.zeros((group.dof, group.dof))
        for k in range(group.dof):
            d = np.zeros(group.dof)
            d[k] = h
            plus, minus = group.exp(xi + d), group.exp(xi - d)
            jl[:, k] = vec((plus @ x.inverse()).log() -
                           (minus @ x.inverse()).log()) / (2 * h)
            jr[:, k] = vec((x.inverse() @ plus).log() -
                           (x.inverse() @ minus).log()) / (2 * h)
        def mat(a):
            return np.reshape(a, (group.dof, group.dof))
        np.testing.assert_allclose(mat(group.jl(xi)), jl, atol=1e-7)
        np.testing.assert_allclose(mat(group.jr(xi)), jr, atol=1e-7)
        np.testing.assert_allclose(mat(group.jl_inv(xi)) @ mat(group.jl(xi)),
                                   np.eye(group.dof), atol=1e-10)
        np.testing.assert_allclose(mat(group.jr_inv(xi)) @ mat(group.jr(xi)),
                                   np.eye(group.dof), atol=1e-10)


@pytest.mark.parametrize("group", GROUPS, ids=lambda g: g.__name__)
def test_batch_functions_match_elementwise(group):
    rng = np.random.default_rng(3)
    # Rotation angles below pi, where Log inverts Exp.
    xi = 0.5 * rng.normal(size=(50, group.dof))
    storage = group.exp_many(xi)
    assert storage.shape == (50, group.num_parameters)
    for i in range(50):
        np.testing.assert_array_equal(storage[i], group.exp(xi[i]).storage())
    np.testing.assert_allclose(np.reshape(group.log_many(storage), xi.shape), xi,
                               atol=1e-9)


def test_storage_round_trip_and_refusal():
    x = lieslam.SE3.exp(np.array([0.1, -0.2, 0.3, 1.0, 2.0, 3.0]))
    y = lieslam.SE3.from_storage(x.storage())
    np.testing.assert_array_equal(x.storage(), y.storage())
    assert repr(x).startswith("SE3(")
    with pytest.raises(ValueError, match="rotation part has norm"):
        lieslam.SE3.from_storage(np.array([0, 0, 0, 2.0, 0, 0, 0]))
