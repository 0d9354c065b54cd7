#!/usr/bin/env python3
"""Writes the fuzz corpus's text and binary seeds (tests/fuzz/corpus/).

The seeds are committed; this script says how they were made, so that a
format change can regenerate them. The guidefield container files (cache,
grid, global surrogate) are written by the library itself instead:
  guidefield_lib_tests --gtest_also_run_disabled_tests \
      --gtest_filter=FuzzCorpus.DISABLED_WriteContainerSeeds
"""
import os
import struct

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")

# A unit box (8 vertices, 6 quads, outward winding) and a tetrahedron.
BOX_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
BOX_Q = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
TET_V = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TET_T = [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]


def write(rel, data):
    path = os.path.join(ROOT, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)


def ply_header(fmt, nv, nf, vertex_props, face_list):
    lines = ["ply", "format %s 1.0" % fmt, "comment guidefield fuzz seed", "element vertex %d" % nv]
    lines += ["property %s %s" % p for p in vertex_props]
    lines += ["element face %d" % nf, "property list %s" % face_list, "end_header"]
    return "\n".join(lines) + "\n"


def meshes():
    # PLY: ASCII box with normals and colours; binary tetrahedra both ways.
    props = [("float", "x"), ("float", "y"), ("float", "z"), ("float", "nx"), ("float", "ny"), ("float", "nz"),
             ("uchar", "red"), ("uchar", "green"), ("uchar", "blue")]
    text = ply_header("ascii", 8, 6, props, "uchar int vertex_indices")
    for v in BOX_V:
        text += "%g %g %g 0 0 1 200 100 50\n" % v
    for q in BOX_Q:
        text += "4 %d %d %d %d\n" % q
    write("mesh_ply/box_ascii.ply", text)

    body = b"".join(struct.pack("<fff", *v) for v in TET_V)
    body += b"".join(struct.pack("<Biii", 3, *t) for t in TET_T)
    write("mesh_ply/tetra_binary_le.ply",
          ply_header("binary_little_endian", 4, 4, [("float", "x"), ("float", "y"), ("float", "z")],
                     "uchar int vertex_indices").encode() + body)

    body = b"".join(struct.pack(">ddd", *v) + struct.pack(">B", 7) for v in TET_V)
    body += b"".join(struct.pack(">Buuu".replace("u", "I"), 3, *t) for t in TET_T)
    write("mesh_ply/tetra_binary_be.ply",
          ply_header("binary_big_endian", 4, 4, [("double", "x"), ("double", "y"), ("double", "z"),
                                                 ("uchar", "quality")],
                     "uint8 uint32 vertex_indices").encode() + body)

    # OBJ: a box of quads with texture coordinates and normals; a tetrahedron.
    text = "# unit box\nmtllib box.mtl\no box\n"
    text += "".join("v %g %g %g\n" % v for v in BOX_V)
    text += "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
    for q in BOX_Q:
        text += "f " + " ".join("%d/%d/1" % (i + 1, k + 1) for k, i in enumerate(q)) + "\n"
    write("mesh_obj/box.obj", text)
    text = "".join("v %g %g %g\n" % v for v in TET_V)
    text += "".join("f %d %d %d\n" % tuple(i + 1 for i in t) for t in TET_T)
    write("mesh_obj/tetra.obj", text)
    text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0.5\ng part\nf -4 -3 -2\nf 1//1 3//1 4//1\n"
    write("mesh_obj/negative_indices.obj", text)

    # OFF: box of quads, tetrahedron with face colours (comments are refused).
    text = "OFF\n8 6 12\n" + "".join("%g %g %g\n" % v for v in BOX_V)
    text += "".join("4 %d %d %d %d\n" % q for q in BOX_Q)
    write("mesh_off/box.off", text)
    text = "OFF\n4 4 0\n" + "".join("%g %g %g\n" % v for v in TET_V)
    text += "".join("3 %d %d %d 255 0 0\n" % t for t in TET_T)
    write("mesh_off/tetra.off", text)

    # STL: binary and ASCII tetrahedra.
    def normal(t):
        a, b, c = (TET_V[i] for i in t)
        u = [b[k] - a[k] for k in range(3)]
        w = [c[k] - a[k] for k in range(3)]
        return (u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0])

    data = b"guidefield fuzz seed".ljust(80, b" ") + struct.pack("<I", len(TET_T))
    for t in TET_T:
        data += struct.pack("<fff", *normal(t))
        for i in t:
            data += struct.pack("<fff", *TET_V[i])
        data += struct.pack("<H", 0)
    write("mesh_stl/tetra_binary.stl", data)
    text = "solid tetra\n"
    for t in TET_T:
        text += " facet normal %g %g %g\n  outer loop\n" % normal(t)
        text += "".join("   vertex %g %g %g\n" % TET_V[i] for i in t)
        text += "  endloop\n endfacet\n"
    write("mesh_stl/tetra_ascii.stl", text + "endsolid tetra\n")


CAMERAS_JSON = """{
  "cameras": [
    {"name": "ladybug", "position": [1.5, -2.25, 1.75], "photo": "ladybug.png"},
    {"name": "photo_7", "position": [0.1, 0.2, 1.6], "model": "pinhole",
     "rotation": [[0, -1, 0], [1, 0, 0], [0, 0, 1]],
     "intrinsics": {"fx": 100, "fy": 120.5, "cx": 50, "cy": 40, "width": 100, "height": 80}}
  ]
}
"""

CAMERAS_DISTORTED_JSON = """{"cameras": [
  {"name": "a", "position": [0, 0, 1.5], "model": "pinhole",
   "rotation": [[1, 0, 0], [0, 0, -1], [0, 1, 0]],
   "intrinsics": {"fx": 500, "fy": 500, "cx": 320, "cy": 240, "width": 640, "height": 480,
                  "distortion": {"model": "opencv", "k1": 0.01, "k2": -0.002, "p1": 0.001, "p2": 0.0005}}},
  {"name": "b", "position": [1, 2, 1.5], "model": "pinhole",
   "rotation": [[1, 0, 0], [0, 0, -1], [0, 1, 0]],
   "intrinsics": {"fx": 300, "fy": 300, "cx": 160, "cy": 120, "width": 320, "height": 240,
                  "distortion": {"model": "simple_radial", "k1": 0.05}}}
]}
"""


def cameras():
    write("cameras_json/two_cameras.json", CAMERAS_JSON)
    write("cameras_json/distorted.json", CAMERAS_DISTORTED_JSON)

    # COLMAP text models.
    write("colmap_text/radial_pinhole/cameras.txt",
          "# Camera list with one line of data per camera:\n"
          "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
          "1 SIMPLE_RADIAL 200 100 150 100 50 0.01\n"
          "2 PINHOLE 640 480 500 510 320 240\n")
    write("colmap_text/radial_pinhole/images.txt",
          "# Image list with two lines of data per image:\n"
          "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
          "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
          "1 0.70710678118654752 0 0.70710678118654752 0 1 2 3 2 view.jpg\n"
          "10.5 20.5 -1 30.5 40.5 17\n"
          "2 1 0 0 0 0 0 1 1 b.png\n"
          "\n")
    write("colmap_text/all_models/cameras.txt",
          "7 SIMPLE_PINHOLE 100 80 90 50 40\n"
          "9 RADIAL 300 200 250 150 100 0.01 -0.002\r\n"
          "10 OPENCV 400 300 410 420 200 150 0.1 0.2 0.001 0.002\n")
    write("colmap_text/all_models/images.txt",
          "5 2 0 0 0 1 0 0 7 e.png\n\n"
          "3 0.9 0.1 -0.3 0.2 0 1 0 9 c.png\n\n"
          "4 1 0 0 0 0 0 0 10 d.png")

    # COLMAP binary (its ReadCamerasBinary / ReadImagesBinary layout).
    cams = struct.pack("<Q", 2)
    cams += struct.pack("<IiQQ", 3, 2, 200, 100) + struct.pack("<4d", 150, 100, 50, 0.01)  # SIMPLE_RADIAL
    cams += struct.pack("<IiQQ", 7, 4, 400, 300) + struct.pack("<8d", 410, 420, 200, 150, 0.1, 0.2, 0.001, 0.002)
    imgs = struct.pack("<Q", 2)
    imgs += struct.pack("<I7dI", 9, 0.9, 0.1, -0.3, 0.2, 1, 2, 3, 7) + b"b.png\0"
    imgs += struct.pack("<Q", 1) + struct.pack("<ddq", 0, 0, 0)
    imgs += struct.pack("<I7dI", 4, 1, 0, 0, 0, -1, 0.5, 2, 3) + b"a.png\0" + struct.pack("<Q", 0)
    write("colmap_binary/radial_opencv/cameras.bin", cams)
    write("colmap_binary/radial_opencv/images.bin", imgs)
    cams = struct.pack("<Q", 1) + struct.pack("<IiQQ", 1, 1, 64, 48) + struct.pack("<4d", 50, 51, 32, 24)  # PINHOLE
    imgs = struct.pack("<Q", 1) + struct.pack("<I7dI", 1, 1, 0, 0, 0, 0, 0, 0, 1) + b"only.jpg\0"
    imgs += struct.pack("<Q", 2) + struct.pack("<ddq", 1.5, 2.5, -1) + struct.pack("<ddq", 3.5, 4.5, 12)
    write("colmap_binary/pinhole/cameras.bin", cams)
    write("colmap_binary/pinhole/images.bin", imgs)

    # Metashape: a frame sensor with its calibration, a spherical one, a
    # group, a chunk transform, one camera not aligned.
    write("metashape_xml/chunk.xml",
          '<?xml version="1.0" encoding="UTF-8"?>\n<document version="1.5.0">\n  <chunk label="Chunk 1">\n'
          '    <sensors next_id="2">\n'
          '      <sensor id="0" label="cam" type="frame"><resolution width="400" height="300"/>\n'
          '        <calibration type="frame" class="adjusted"><resolution width="400" height="300"/>\n'
          '          <f>350</f><cx>3.5</cx><cy>-2.25</cy><k1>0.01</k1><k2>-0.002</k2><k3>0.0003</k3>'
          '<p1>0.0004</p1><p2>-0.0005</p2></calibration>\n      </sensor>\n'
          '      <sensor id="1" label="pano" type="spherical"><resolution width="2048" height="1024"/></sensor>\n'
          '    </sensors>\n    <cameras>\n'
          '      <camera id="0" sensor_id="0" label="a.jpg"><transform>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</transform></camera>\n'
          '      <group id="0" label="Group &amp; co" type="folder">\n'
          '        <camera id="1" sensor_id="0" label="b.jpg"><transform>0 -1 0 1 1 0 0 2 0 0 1 3 0 0 0 1</transform></camera>\n'
          '        <camera id="2" sensor_id="1" label="pano"><transform>1 0 0 4 0 1 0 8 0 0 1 12 0 0 0 1</transform></camera>\n'
          '      </group>\n'
          '      <camera id="3" sensor_id="0" label="lost.jpg"/>\n'
          '    </cameras>\n'
          '    <transform><rotation>1 0 0 0 1 0 0 0 1</rotation><translation>100 -20 5</translation>'
          '<scale>0.25</scale></transform>\n'
          '  </chunk>\n</document>\n')
    write("metashape_xml/fx_fy.xml",
          "<document><chunk><sensors><sensor id=\"0\" type=\"frame\"><resolution width=\"40\" height=\"30\"/>"
          "<calibration><resolution width=\"40\" height=\"30\"/><fx>30</fx><fy>31</fy></calibration></sensor>"
          "</sensors><cameras><camera id=\"0\" sensor_id=\"0\" label=\"x\"><transform>"
          "1 0 0 0 0 -1 0 0 0 0 -1 2 0 0 0 1</transform></camera></cameras></chunk></document>\n")


def scenes():
    mesh = "".join("v %g %g %g\n" % (4 * x - 1, 4 * y - 1, 3 * z) for x, y, z in BOX_V)
    mesh += "".join("f %d %d %d %d\n" % tuple(i + 1 for i in q) for q in BOX_Q)
    cams = '{"cameras": [{"name": "a", "position": [0.5, 0.25, 1.5]},\n' \
           '             {"name": "b", "position": [2, 2.5, 1.25], "model": "omnidirectional"}]}\n'
    write("scene_json/full/mesh.obj", mesh)
    write("scene_json/full/cameras.json", cams)
    write("scene_json/full/scene.json",
          '{"mesh": "mesh.obj", "cameras": "cameras.json", "eye_height": 1.7, "bounds": [0, -1, 2, 2.5],\n'
          ' "view": {"width": 64, "height": 48, "fov_deg": 50, "fov_axis": "vertical"},\n'
          ' "c_invisible": 0.5, "metric": "ulr"}\n')
    write("scene_json/minimal/mesh.obj", mesh)
    write("scene_json/minimal/cameras.json", cams)
    write("scene_json/minimal/scene.json", '{"mesh": "mesh.obj", "cameras": "cameras.json"}\n')

    write("truth_json/bathhouse/truth_mesh.obj", mesh)
    write("truth_json/bathhouse/truth.json", '{"mesh": "truth_mesh.obj", "texture": "bathhouse"}\n')

    write("reference_json/two_poses.json", """{
 "command": "guidefield reference --scene scene.json --seed 1",
 "fingerprint": "35d61734b7c97a74",
 "width": 640,
 "height": 480,
 "units": "x_m, y_m metres; theta_deg degrees; gradient [per m, per m, per degree]",
 "poses": [
  {"x_m": 4.116070082373678, "y_m": 3.112401409663713, "theta_deg": 206.6780520071001, "kind": "open",
   "phi": 0.04720395626498838, "gradient": [-0.13753485920224356, 0.056901968763340416, -4.936152152734652e-05],
   "error_estimate": 0.01100562670053677, "outside_fraction": 0.0, "texture": 33},
  {"x_m": 4.1, "y_m": 3.1, "theta_deg": 206.6, "kind": "open", "phi": 0.047219543217797005,
   "gradient": [-0.13734787704401188, 0.06379187189395216, 0.00012053376492237859],
   "error_estimate": 0.010779055789036786,
   "gradient_forward": [-0.13469403260435364, 0.06188217893935343, 0.00011511410892299315],
   "gradient_backward": [-0.14252565597141975, 0.05602270607642671, -0.0008623474717585465],
   "noise_forward": [0.004696597444458234, 0.006134967606390572, 1.44222957951433e-05],
   "noise_backward": [0.0021127693864892417, 0.0035906759998829557, 0.00022057686968080957],
   "kink": [false, false, true],
   "uncertainty": [0.002574967088905106, 0.004839429386062091, 0.00022057686968080957],
   "outside_fraction": 0.0, "texture": 33}
 ]
}
""")

    write("trajectory_csv/simulate.csv", "t,x,y,theta,phi\n0,3.7,4.2,225,0.1\n0.05,3.67,4.17,225.5,0.11\n"
                                         "0.1,3.64,4.14,226,0.12\n")
    write("trajectory_csv/reordered.csv", "x,theta,t,y,phi\r\n1.5,90,0,2.5,0.1\r\n1.6,91,0.5,2.4,0.2\r\n")

    # Planners.
    write("scenario_csv/walk.csv", "# a scripted walk\nt,vx,vy,omega\n0,0.5,0,0\n\n1.5,0.5,0.25,-10\n3,0,0,40\n")
    write("scenario_csv/columns.csv", "note, omega ,t,vy,vx\nstart,1e1,0,-.25,+0.5\nturn,0,1,0,0\nturn,0,1,0,1\n")
    write("guidance_json/all.json", '{"alpha": 4800, "gain_x": 1, "gain_y": 1.5, "gain_theta": 25,\n'
                                    ' "max_correction_mps": 0.2, "max_correction_dps": 15}\n')
    write("guidance_json/some.json", '{"alpha": 10, "gain_theta": 5}\n')


if __name__ == "__main__":
    meshes()
    cameras()
    scenes()
