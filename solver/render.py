"""A fast numpy rasteriser for 2-D views of a simulation (x along the tank, vertical up):
particles coloured by speed, planes drawn as lines. 3-D scenes are shown as a side view
(x-z projection). Used by the CLI's pictures and videos and by the environments' rgb_array."""

import numpy as np

# a perceptual-ish blue -> cyan -> yellow -> red ramp (speed colouring)
_RAMP = np.array([[20, 50, 160], [30, 150, 220], [120, 220, 200], [250, 220, 60], [220, 60, 40]],
                 dtype=np.float64)


def colour_ramp(u):
    """RGB (uint8) for values u in [0, 1]."""
    u = np.clip(np.asarray(u, float), 0.0, 1.0) * (len(_RAMP) - 1)
    k = np.minimum(u.astype(int), len(_RAMP) - 2)
    w = (u - k)[..., None]
    return ((1 - w) * _RAMP[k] + w * _RAMP[k + 1]).astype(np.uint8)


class Rasterizer:
    """Maps the box [x0, x1] x [z0, z1] (m) onto an image of ``width`` pixels; ``z_stretch``
    exaggerates the vertical scale (long flumes are flat)."""

    def __init__(self, x0, x1, z0, z1, width=640, z_stretch=1.0):
        if not (x1 > x0 and z1 > z0):
            raise ValueError("the view box must have positive extent")
        if not (isinstance(width, int) and 16 <= width <= 8192):
            raise ValueError(f"width must be an integer pixel count in [16, 8192], got {width!r}")
        self.x0, self.x1, self.z0, self.z1 = x0, x1, z0, z1
        self.width = width
        if not (z_stretch > 0):
            raise ValueError(f"z_stretch must be > 0, got {z_stretch!r}")
        self.scale = width / (x1 - x0)
        self.zscale = self.scale * z_stretch
        self.height = max(16, int(round((z1 - z0) * self.zscale)))
        self.height += self.height % 2       # even sizes for video encoders
        self.width += self.width % 2

    def to_px(self, x, z):
        i = ((np.asarray(x) - self.x0) * self.scale).astype(int)
        j = (self.height - 1 - (np.asarray(z) - self.z0) * self.zscale).astype(int)
        return i, j

    def blank(self, colour=(245, 245, 245)):
        img = np.empty((self.height, self.width, 3), dtype=np.uint8)
        img[:] = colour
        return img

    def particles(self, img, x, z, rgb, radius_px=1, radius_z_px=None):
        """Square dots of 2 radius - 1 pixels (``radius_z_px`` vertically, default the same)."""
        rz = radius_px if radius_z_px is None else radius_z_px
        i, j = self.to_px(x, z)
        for di in range(-radius_px + 1, radius_px):
            for dj in range(-rz + 1, rz):
                ii, jj = i + di, j + dj
                ok = (ii >= 0) & (ii < self.width) & (jj >= 0) & (jj < self.height)
                img[jj[ok], ii[ok]] = rgb[ok]

    def splat(self, img, x, z, size, rgb):
        """Each particle as the rectangle of its own size (``size`` m across, centred on it),
        at least a pixel: a lattice of spacing ``size`` is drawn without gaps between rows or
        columns, at any scale and vertical stretch."""
        x0 = ((np.asarray(x) - 0.5 * size - self.x0) * self.scale)
        x1 = ((np.asarray(x) + 0.5 * size - self.x0) * self.scale)
        # rows: pixel j covers z from z1 - (j + 1)/zscale to z1 - j/zscale (to_px's mapping)
        ztop = self.height - (np.asarray(z) + 0.5 * size - self.z0) * self.zscale
        zbot = self.height - (np.asarray(z) - 0.5 * size - self.z0) * self.zscale
        i0 = np.floor(x0).astype(int)
        i1 = np.maximum(np.ceil(x1).astype(int), i0 + 1)
        j0 = np.floor(ztop).astype(int) - 1
        j1 = np.maximum(np.ceil(zbot).astype(int) - 1, j0 + 1)
        wi = int(np.max(i1 - i0)) if len(i0) else 0
        wj = int(np.max(j1 - j0)) if len(j0) else 0
        for di in range(wi):
            for dj in range(wj):
                ii, jj = i0 + di, j0 + dj
                ok = (ii < i1) & (jj < j1) & (ii >= 0) & (ii < self.width) & (jj >= 0) & (jj < self.height)
                img[jj[ok], ii[ok]] = rgb[ok]

    def line(self, img, xa, za, xb, zb, colour=(40, 40, 40), thick=2):
        n = int(max(abs(xb - xa) * self.scale, abs(zb - za) * self.zscale)) + 2
        xs = np.linspace(xa, xb, n)
        zs = np.linspace(za, zb, n)
        rgb = np.tile(np.array(colour, np.uint8), (n, 1))
        self.particles(img, xs, zs, rgb, radius_px=thick)


def render_simulation(sim, width=640, speed_scale=None, rast=None):
    """RGB frame (H x W x 3 uint8) of a simulation: particles coloured by speed (scaled by
    ``speed_scale`` m/s, default the scene's v_ref), walls as dark lines."""
    sc = sim.scene
    dim = sc.dim
    if rast is None:
        rast = Rasterizer(sc.tank_lo[0], sc.tank_hi[0], sc.tank_lo[-1], sc.tank_hi[-1], width)
    img = rast.blank()
    pt = sim.particles
    sp = np.sqrt((pt.v ** 2).sum(axis=1))
    vs = sc.v_ref * 0.5 if speed_scale is None else speed_scale
    rast.splat(img, pt.x[:, 0], pt.x[:, dim - 1], sc.dx, colour_ramp(sp / vs))
    draw_planes(sim, rast, img)
    return img


def draw_planes(sim, rast, img):
    dim = sim.dim
    sc = sim.scene
    z_top = sc.tank_hi[-1]
    for wall in sim.planes:
        P, n = wall.point, wall.normal
        if abs(n[0]) < 1e-9 and dim == 3:
            continue      # side walls of a 3-D tank are not drawn in a side view
        # direction along the plane in the x-z view
        t = np.array([-n[dim - 1], n[0]])
        if abs(t[1]) > 1e-9:        # (near) vertical wall: from the floor to the top
            s0 = (sc.tank_lo[-1] - P[dim - 1]) / t[1]
            s1 = (z_top - P[dim - 1]) / t[1]
        else:
            s0 = (sc.tank_lo[0] - P[0]) / t[0]
            s1 = (sc.tank_hi[0] - P[0]) / t[0]
        rast.line(img, P[0] + s0 * t[0], P[dim - 1] + s0 * t[1], P[0] + s1 * t[0],
                  P[dim - 1] + s1 * t[1])
