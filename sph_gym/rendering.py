"""Rendering for the flume environments: a fast rgb_array rasteriser (particles coloured by
speed, walls, the probe region, the target wave) and a human window (pygame, imported lazily)."""
import numpy as np

from solver.render import Rasterizer, render_simulation


class FlumeRenderer:
    """Draws a flume environment's simulation. ``width`` in pixels."""

    def __init__(self, sim, width=960):
        sc = sim.scene
        z1 = min(sc.tank_hi[-1], 1.6 * (sc.depth or sc.tank_hi[-1]))
        aspect = (sc.tank_hi[0] - sc.tank_lo[0]) / (z1 - sc.tank_lo[-1])
        # exaggerate the vertical so a long flume's waves show (about 3:1 images)
        self.rast = Rasterizer(sc.tank_lo[0], sc.tank_hi[0], sc.tank_lo[-1], z1, width,
                               z_stretch=max(1.0, aspect / 3.0))
        self.window = None
        self.clock = None

    def rgb(self, sim, probe_x=None, target=None, speed_scale=None):
        """``target``: optional (x, eta) of the target wave to overlay (m); ``speed_scale``:
        the speed (m/s) shown in the ramp's top colour."""
        r = self.rast
        d = sim.scene.depth or 0.0
        if getattr(sim, "tank", None) is not None:       # the linear backend: no particles
            img = self._modal(sim, d)
        else:
            img = render_simulation(sim, rast=r, speed_scale=speed_scale)
        if probe_x is not None:
            lo, hi = probe_x
            i0, _ = r.to_px(lo, 0.0)
            i1, _ = r.to_px(hi, 0.0)
            band = img[:, max(i0, 0):min(i1 + 1, r.width)]
            band[...] = (0.85 * band + 0.15 * np.array([255, 200, 0])).astype(np.uint8)
        # still-water level, dotted
        i = np.arange(0, r.width, 6)
        _, j = r.to_px(np.zeros(1), np.array([d]))
        img[np.clip(j[0], 0, r.height - 1), i] = (90, 90, 90)
        if target is not None:
            xs, eta = target
            ii, jj = r.to_px(xs, d + eta)
            ok = (ii >= 0) & (ii < r.width) & (jj >= 0) & (jj < r.height)
            img[jj[ok], ii[ok]] = (200, 30, 30)
        return img

    def _modal(self, sim, d):
        """The linear backend's tank: the water below its surface eta(x), the paddle a line."""
        r = self.rast
        img = r.blank()
        xs = r.x0 + (np.arange(r.width) + 0.5) / r.scale
        tank = sim.tank
        inside = (xs >= 0.0) & (xs <= tank.length)
        eta = np.where(inside, tank.elevation(np.clip(xs, 0.0, tank.length)), -np.inf)
        _, j_top = r.to_px(xs, d + eta)
        _, j_floor = r.to_px(xs, np.zeros_like(xs))
        rows = np.arange(r.height)[:, None]
        water = inside[None, :] & (rows >= j_top[None, :]) & (rows <= j_floor[None, :])
        img[water] = (70, 130, 200)
        x_wall = sim.wall_state()[0] * sim.lever
        r.line(img, x_wall, 0.0, x_wall, 1.5 * d)
        r.line(img, tank.length, 0.0, tank.length, 1.5 * d)
        r.line(img, r.x0, 0.0, r.x1, 0.0)
        return img

    def show(self, frame, fps):
        try:
            import pygame
        except ImportError as e:
            raise ImportError('render_mode="human" needs pygame: pip install "sph-gym[human]" '
                              '(or pip install pygame)') from e
        if self.window is None:
            pygame.init()
            pygame.display.init()
            self.window = pygame.display.set_mode((frame.shape[1], frame.shape[0]))
            pygame.display.set_caption("sph-gym")
            self.clock = pygame.time.Clock()
        surf = pygame.surfarray.make_surface(np.transpose(frame, (1, 0, 2)))
        self.window.blit(surf, (0, 0))
        pygame.event.pump()
        pygame.display.flip()
        self.clock.tick(fps)

    def close(self):
        if self.window is not None:
            import pygame
            pygame.display.quit()
            pygame.quit()
            self.window = None
