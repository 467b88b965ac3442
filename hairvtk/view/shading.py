"""Hair shading on the GPU: Kajiya-Kay along the strands' NURBS tangents, through VTK's shader tags.

The strand meshes carry a point array ``Tangents`` (the unit centreline
derivative, :attr:`hairvtk.Groom.tangents`, the same along each ring). The
hair actor's own ``vtkPolyDataMapper`` feeds it to the vertex shader as the
attribute ``hairTangentMC`` (``MapDataArrayToVertexAttribute``), with the
occlusion term ``HairOcclusion`` as ``hairOcclusionMC``; shader replacements
on the actor's ``vtkOpenGLShaderProperty`` carry both to the fragment shader
(through the geometry shader VTK uses for wide lines, when a mesh of lines is drawn) and,
after VTK's light loop (``//VTK::Light::Impl``, kept: render passes such as
SSAO add their own code there), overwrite its colour with, for each light ``L``
(in camera coordinates, so they move with the camera like pyvista's light
kit), with ``T`` the tangent, ``N`` the surface normal, ``V`` the eye direction
and ``H = normalize(L + V)``:

- diffuse ``kd sin(T, L)`` (Kajiya and Kay 1989), softened by a wrapped
  ``N . L`` so the strand's far side is darker;
- two specular lobes along the strand (Scheuermann's 2004 reading of
  Marschner's): ``sin(T1, H)^p1`` white, with the tangent shifted towards the
  root, and ``sin(T2, H)^p2`` in the hair's colour, shifted towards the tip,
  so the sheen runs across the strands as a band;
- times the point's occlusion.

This route (rather than VTK's PBR ``anisotropy`` with tangents) was chosen
because it is Kajiya-Kay itself, runs on llvmpipe's OpenGL 4.5 under EGL and
Xvfb alike, keeps one draw of one actor, and costs one extra vertex attribute
and a few dozen fragment instructions (``scripts/bench_shading.py``).
"""

from __future__ import annotations

import numpy as np

#: Lights in camera coordinates (x right, y up, z towards the viewer): direction towards
#: the light, colour (intensity folded in). A warm key from the upper left, a cool fill from
#: the right and a rim from behind that gives the hair its edge sheen.
LIGHTS = (
    ((-0.45, 0.62, 0.64), (1.00, 0.96, 0.90)),
    ((0.75, 0.05, 0.66), (0.30, 0.32, 0.36)),
    ((0.15, 0.55, -0.82), (0.50, 0.50, 0.52)),
)
#: Material: ambient, diffuse, the two lobes' strengths, exponents and tangent shifts
#: (along the normal, in units of the tangent), and the wrap of the self-shadowing term.
MATERIAL = {"ambient": 0.14, "diffuse": 0.8, "specular1": 0.32, "specular2": 0.35,
            "power1": 90.0, "power2": 28.0, "shift1": -0.12, "shift2": 0.10, "wrap": 0.45,
            "self_shadow": 0.55}
#: Names of the point arrays the shader reads.
TANGENTS = "Tangents"
OCCLUSION = "HairOcclusion"
COLORS = "HairColor"


def _vec(values, *, unit: bool = False) -> str:
    v = np.asarray(values, dtype=float)
    if unit:
        v = v / np.linalg.norm(v)
    return "vec3(" + ", ".join(f"{x:.6f}" for x in v) + ")"


def fragment_lighting() -> str:
    """The GLSL that replaces ``//VTK::Light::Impl`` in the hair actor's fragment shader.

    Returns
    -------
    str
        Kajiya-Kay's two shifted specular lobes and the wrapped diffuse term for each of
        :data:`LIGHTS`, with :data:`MATERIAL`'s constants, times the point's occlusion.
    """
    m = {key: f"{value:.6f}" for key, value in MATERIAL.items()}
    lines = [
        "  vec3 hairT = normalize(hairTangentVCVSOutput);",
        "  vec3 hairN = normalize(normalVCVSOutput);",
        "  vec3 hairV = cameraParallel == 1 ? vec3(0.0, 0.0, 1.0) : normalize(-vertexVC.xyz);",
        f"  vec3 hairT1 = normalize(hairT + {m['shift1']} * hairN);",
        f"  vec3 hairT2 = normalize(hairT + {m['shift2']} * hairN);",
        f"  vec3 hairLit = {m['ambient']} * diffuseColor;",
        "  vec3 hairL; vec3 hairH; float hairTL; float hairWrap; float hairS;",
    ]
    for direction, color in LIGHTS:
        lines += [
            f"  hairL = {_vec(direction, unit=True)};",
            "  hairTL = dot(hairT, hairL);",
            f"  hairWrap = clamp((dot(hairN, hairL) + {m['wrap']}) / (1.0 + {m['wrap']}),"
            " 0.0, 1.0);",
            "  hairH = normalize(hairL + hairV);",
            f"  hairS = {m['specular1']} * pow(sqrt(max(0.0, 1.0 - pow(dot(hairT1, hairH), 2.0))), "
            f"{m['power1']});",
            f"  hairLit += {_vec(color)} * ({m['diffuse']} * sqrt(max(0.0, 1.0 - hairTL * hairTL))"
            f" * mix(1.0, hairWrap, {m['self_shadow']}) * diffuseColor + hairWrap * (vec3(hairS)"
            f" + {m['specular2']} * pow(sqrt(max(0.0, 1.0 - pow(dot(hairT2, hairH), 2.0))), "
            f"{m['power2']}) * diffuseColor));",
        ]
    lines.append("  fragOutput0 = vec4(hairLit * hairOcclusionVCVSOutput, opacity);")
    return "\n".join(lines) + "\n"


def apply_hair_shader(actor) -> None:
    """Give ``actor`` the hair shading of the module text.

    Parameters
    ----------
    actor : vtkActor
        A ``vtkPolyDataMapper``'s actor, whose input has :data:`TANGENTS` and
        :data:`OCCLUSION` point arrays; its shader replacements are set anew.
    """
    mapper = actor.GetMapper()
    # VTK shifts and scales a large mesh's coordinates by its bounds, axis by axis, and folds
    # that into MCVCMatrix, which the tangents pass through: they would be stretched by the
    # groom's extents, and the shading would depend on the groom's size (and on a chunk's
    # bounds, hairvtk.sweep.composite). The points are float32 already: nothing to gain.
    mapper.SetVBOShiftScaleMethod(mapper.DISABLE_SHIFT_SCALE)
    mapper.MapDataArrayToVertexAttribute("hairTangentMC", TANGENTS, 0, -1)
    mapper.MapDataArrayToVertexAttribute("hairOcclusionMC", OCCLUSION, 0, -1)
    sp = actor.GetShaderProperty()
    sp.ClearAllShaderReplacements()
    sp.AddVertexShaderReplacement(
        "//VTK::Normal::Dec", True,
        "//VTK::Normal::Dec\nin vec3 hairTangentMC;\nout vec3 hairTangentVCVSOutput;\n"
        "in float hairOcclusionMC;\nout float hairOcclusionVCVSOutput;\n", False)
    sp.AddVertexShaderReplacement(
        "//VTK::Normal::Impl", True,
        "//VTK::Normal::Impl\n"
        "  hairTangentVCVSOutput = (MCVCMatrix * vec4(hairTangentMC, 0.0)).xyz;\n"
        "  hairOcclusionVCVSOutput = hairOcclusionMC;\n", False)
    # lines wider than a pixel go through VTK's geometry shader: pass both through it
    sp.AddGeometryShaderReplacement(
        "void main()", False,
        "in vec3 hairTangentVCVSOutput[];\nout vec3 hairTangentVCGSOutput;\n"
        "in float hairOcclusionVCVSOutput[];\nout float hairOcclusionVCGSOutput;\n"
        "void main()", False)
    sp.AddGeometryShaderReplacement(
        "vertexVCGSOutput = vertexVCVSOutput[i];", False,
        "vertexVCGSOutput = vertexVCVSOutput[i];\n"
        "    hairTangentVCGSOutput = hairTangentVCVSOutput[i];\n"
        "    hairOcclusionVCGSOutput = hairOcclusionVCVSOutput[i];", False)
    sp.AddFragmentShaderReplacement(
        "//VTK::Normal::Dec", True,
        "//VTK::Normal::Dec\nin vec3 hairTangentVCVSOutput;\nin float hairOcclusionVCVSOutput;\n",
        False)
    # after VTK's own light loop, keeping its tag: render passes (SSAO) hook into it
    sp.AddFragmentShaderReplacement("//VTK::Light::Impl", False,
                                    "//VTK::Light::Impl\n" + fragment_lighting(), False)


def hair_mapper(mesh, *, colors: bool):
    """A ``vtkPolyDataMapper`` for ``mesh``; with ``colors``, its :data:`COLORS` RGB drawn as is.

    Parameters
    ----------
    mesh : pyvista.PolyData
        The hair mesh (point arrays :data:`TANGENTS`, :data:`OCCLUSION`, and with ``colors``
        :data:`COLORS`).
    colors : bool
        Whether the points' own colours are drawn (else the actor's single colour).

    Returns
    -------
    vtkPolyDataMapper
    """
    from ..mesh._vtk import vtkPolyDataMapper

    mapper = vtkPolyDataMapper()
    mapper.SetInputData(mesh)
    if colors:
        mapper.SetScalarModeToUsePointFieldData()
        mapper.SelectColorArray(COLORS)
        mapper.SetColorModeToDirectScalars()
        mapper.ScalarVisibilityOn()
    else:
        mapper.ScalarVisibilityOff()
    return mapper
