"""Screenshots of an X display (xwd) as numpy RGB images, for tests of what rviz shows."""
import struct
import subprocess

import numpy as np


def grab(display):
    """The whole screen of ``display`` (e.g. ':99') as an (h, w, 3) uint8 array."""
    raw = subprocess.run(['xwd', '-root', '-silent', '-display', display], check=True, capture_output=True).stdout
    return parse_xwd(raw)


def parse_xwd(data):
    """A ZPixmap XWD image of a TrueColor screen (3 or 4 bytes a pixel)."""
    h = struct.unpack('>25I', data[:100])
    header_size, width, height = h[0], h[4], h[5]
    byte_order, bits_per_pixel, bytes_per_line, ncolors = h[7], h[11], h[12], h[19]
    step = bytes_per_line // width  # bytes per pixel as stored (4 on a 24-bit TrueColor screen)
    if step not in (3, 4):
        raise ValueError('cannot read %d bytes per pixel (%d bits per pixel)' % (step, bits_per_pixel))
    offset = header_size + ncolors * 12
    px = np.frombuffer(data[offset:offset + bytes_per_line * height], dtype=np.uint8).reshape(height, bytes_per_line)
    px = px[:, :width * step].reshape(height, width, step)
    if step == 3:
        return np.ascontiguousarray(px[:, :, [2, 1, 0]] if byte_order == 0 else px)
    return np.ascontiguousarray(px[:, :, [2, 1, 0]] if byte_order == 0 else px[:, :, [1, 2, 3]])
