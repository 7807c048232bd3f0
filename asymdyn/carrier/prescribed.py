"""The carrier's equations when its motion is prescribed: eq. 12 of *Equations of Motion
of a Carrier Supporting Dynamically Unbalanced and Asymmetric Flywheels in an Inertial
Medium* (Prikl. Mat. Mekh. 51(5), 1987), "the carrier paper".

With q1(t) given, the paper's eq. 11 is an equation for the flywheel angles alone,

    R = I phi'' + J phi' + K1 V' + M1 V - F1 = 0,     V = A q1',  V' = A q1'' + D q1',

and every term is a sum over the bodies: the carrier's own part depends on the motion
only, and flywheel s adds a part that depends on its own phi_s, phi_s', phi_s'' only,

    rho_s = I_s phi_s'' + J_s phi_s' + K_s V' + (Phi K_s + K_s*) V - F_s,

(K_s = L_s Theta_s L_s^T, K_s* = L_s ([<e1>] Theta_s - Theta_s [<e1>]) L_s^T phi_s', F_s
its weight). That separation makes the derivatives cheap: perturbing every flywheel's
angle at once gives all m columns of dR/dphi in one evaluation.
"""

from __future__ import annotations

import numpy as np

from asymdyn.carrier.equations import E1_BLOCK, F_SPIN, CarrierSystem, external_screw, flywheel_frames
from asymdyn.rigid.rotation import kinematic_matrices, orientation
from asymdyn.rigid.spatial import cross, force_cross, matvec


class PrescribedMotion:
    """R(phi, phi', phi'') at fixed times, for a carrier moving as prescribed.

    Parameters
    ----------
    system : CarrierSystem
    q1, q1d, q1dd : ndarray (n, 6)
        The motion (O1 in E0, angles) and its first two derivatives at the n times.

    Examples
    --------
    >>> import numpy as np
    >>> from asymdyn.carrier import assemble, carrier_from_dict
    >>> c = carrier_from_dict({"carrier": {"mass": 10, "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
    ...     "flywheels": [{"at": [0, 0, 0], "axis": [0, 0], "mass": 1, "inertia": [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]]}]})
    >>> still = PrescribedMotion(assemble(c), np.zeros((1, 6)), np.zeros((1, 6)), np.zeros((1, 6)))
    >>> still.residual(np.zeros((1, 1)), np.zeros((1, 1)), np.ones((1, 1))).round(6).tolist()  # held still: I phi'' - F1
    [[0.0, 0.0, 107.87315, 0.1, 0.0, 0.0]]
    """

    def __init__(self, system: CarrierSystem, q1: np.ndarray, q1d: np.ndarray, q1dd: np.ndarray):
        self.system = system
        name = system.carrier.angles
        q1, q1d, q1dd = (np.asarray(x, dtype=float) for x in (q1, q1d, q1dd))
        A, D = kinematic_matrices(name, q1, q1d)
        C1 = orientation(name, q1[..., 3:])
        self.V = matvec(A, q1d)
        self.Vd = matvec(A, q1dd) + matvec(D, q1d)
        self.Phi = force_cross(self.V)
        self.g1 = np.swapaxes(C1, -1, -2) @ system.gravity  # gravity in E1, (n, 3)
        # the carrier's own part: everything but the flywheels (their weight is theirs)
        K0 = system.Theta_fixed + system.Lambda
        phi_any = np.zeros(q1.shape[:-1] + (system.m,))
        F_all = external_screw(system, q1[..., :3], C1, self.V, phi_any)
        F_fw = self._weights(phi_any).sum(axis=-2)
        self.R0 = matvec(K0, self.Vd) + matvec(self.Phi @ K0, self.V) - (F_all - F_fw)
        self.n = len(q1)

    def _weights(self, phi: np.ndarray) -> np.ndarray:
        """Each flywheel's weight as a screw about O1 in E1, (n, m, 6)."""
        system = self.system
        Cs, _ = flywheel_frames(system, phi)
        cog = system.fw_origin + (Cs @ system.fw_cog[..., None])[..., 0]  # (n, m, 3)
        f = system.fw_mass[:, None] * self.g1[..., None, :]  # (n, m, 3)
        return np.concatenate([f, cross(cog, f)], axis=-1)

    def terms(self, phi, phid, phidd) -> tuple[np.ndarray, np.ndarray]:
        """Each flywheel's part rho_s (n, m, 6) and its I_s = dR/dphi_s'' (n, m, 6).

        Parameters
        ----------
        phi, phid, phidd : ndarray (n, m)

        Returns
        -------
        rho, I_cols : ndarray (n, m, 6)
        """
        system = self.system
        # float, or complex for the complex-step derivatives of linearised()
        phi, phid, phidd = (np.asarray(x) for x in (phi, phid, phidd))
        phi, phid, phidd = (x.astype(np.result_type(x, float)) for x in (phi, phid, phidd))
        _, Ls = flywheel_frames(system, phi)  # (n, m, 6, 6)
        LsT = np.swapaxes(Ls, -1, -2)
        Th = system.fw_theta  # (m, 6, 6)
        ThF = Th @ F_SPIN  # (m, 6)
        Is = matvec(Ls, ThF)  # (n, m, 6)
        spin = matvec(Ls, matvec(E1_BLOCK, ThF))  # L_s [<e1>] Theta_s f_s
        Phi = self.Phi[..., None, :, :]
        V, Vd = self.V[..., None, :], self.Vd[..., None, :]
        LtV, LtVd = matvec(LsT, V), matvec(LsT, Vd)
        KsVd = matvec(Ls, matvec(Th, LtVd))
        KsV = matvec(Ls, matvec(Th, LtV))
        comm = E1_BLOCK @ Th - Th @ E1_BLOCK
        KstarV = matvec(Ls, matvec(comm, LtV)) * phid[..., None]
        Js_phid = (matvec(Phi, Is) + spin * phid[..., None]) * phid[..., None]
        self.drive = Is * phidd[..., None] + Js_phid  # I_s phi_s'' + J_s phi_s': what the flywheel exerts
        rho = self.drive + KsVd + matvec(Phi, KsV) + KstarV - self._weights(phi)
        return rho, Is

    def flywheel_screw(self, phi, phid, phidd) -> np.ndarray:
        """P = I phi'' + J phi' - R: the screw the flywheels must exert on the carrier
        for it to move as prescribed (eq. 12's right-hand side), (n, 6).

        Parameters
        ----------
        phi, phid, phidd : ndarray (n, m)

        Returns
        -------
        ndarray (n, 6)
        """
        rho, _ = self.terms(phi, phid, phidd)
        return self.drive.sum(axis=-2) - (self.R0 + rho.sum(axis=-2))

    def residual(self, phi, phid, phidd) -> np.ndarray:
        """R at every time, (n, 6).

        Parameters
        ----------
        phi, phid, phidd : ndarray (n, m)

        Returns
        -------
        ndarray (n, 6)
        """
        return self.R0 + self.terms(phi, phid, phidd)[0].sum(axis=-2)

    def linearised(self, phi, phid, phidd):
        """R and its derivatives with respect to phi, phi' (complex steps, all flywheels
        at once) and phi'' (exact: I), each (n, 6, m).

        The complex step ``Im R(phi + i h) / h`` has no subtraction, so the derivative is
        exact to rounding whatever h: Newton near a singular I (cond 1e10 and more) needs
        that -- central differences (error ~1e-10) stalled it there. Each flywheel's part
        depends on its own angle only, so one evaluation gives all m columns.

        Parameters
        ----------
        phi, phid, phidd : ndarray (n, m)

        Returns
        -------
        R : ndarray (n, 6)
        dR_dphi, dR_dphid, dR_dphidd : ndarray (n, 6, m)

        Examples
        --------
        >>> import numpy as np
        >>> from asymdyn.carrier import assemble, carrier_from_dict
        >>> c = carrier_from_dict({"carrier": {"mass": 10, "inertia": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]},
        ...     "flywheels": [{"at": [0, 0, 0.1], "axis": [0, 0], "mass": 1, "cog": [0, 0.01, 0],
        ...                    "inertia": [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]]}]})
        >>> pm = PrescribedMotion(assemble(c), np.zeros((1, 6)), np.zeros((1, 6)), np.zeros((1, 6)))
        >>> x = (np.full((1, 1), 0.3), np.full((1, 1), 50.0), np.zeros((1, 1)))
        >>> _, dp, _, _ = pm.linearised(*x)
        >>> h = 1e-6
        >>> fd = (pm.residual(x[0] + h, *x[1:]) - pm.residual(x[0] - h, *x[1:])) / (2 * h)
        >>> bool(np.allclose(dp[0, :, 0], fd[0], rtol=1e-6, atol=1e-9))
        True
        """
        h = 1e-30
        dp = self.terms(np.asarray(phi) + 1j * h, phid, phidd)[0].imag / h
        dv = self.terms(phi, np.asarray(phid) + 1j * h, phidd)[0].imag / h
        rho, Is = self.terms(phi, phid, phidd)  # last: self.drive stays the real one
        sw = lambda x: np.swapaxes(x, -1, -2)  # noqa: E731  (n, m, 6) -> (n, 6, m)
        return self.R0 + rho.sum(axis=-2), sw(dp), sw(dv), sw(Is)

    def subset(self, idx) -> PrescribedMotion:
        """The same equations at some of the times (a window of the horizon).

        Parameters
        ----------
        idx : slice or ndarray of int

        Returns
        -------
        PrescribedMotion
        """
        out = object.__new__(PrescribedMotion)
        out.system = self.system
        for k in ("V", "Vd", "Phi", "g1", "R0"):
            setattr(out, k, getattr(self, k)[idx])
        out.n = len(out.V)
        return out
