#!/usr/bin/env python3
"""Posed vertices of the shared morph-target assets, worked out from the files alone.

Independent of ohref's code: reads the glTF JSON and its buffers with json and struct, samples
LINEAR weights channels, applies every morph target with its weight (glTF 2.0 §3.7.2.2:
p + Σ wᵢ·Δᵢ, then the node's world matrix), in double precision. Prints the C++ table that
ref/pose/morph_assets_test.cpp asserts ohref's posed vertices against.

    tools/pose-check/morph_reference.py ../shared/assets
"""
import base64
import json
import math
import os
import struct
import sys

SIZES = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
FORMATS = {5120: 'b', 5121: 'B', 5122: 'h', 5123: 'H', 5125: 'I', 5126: 'f'}
COMPONENTS = {'SCALAR': 1, 'VEC2': 2, 'VEC3': 3, 'VEC4': 4, 'MAT4': 16}


def load(path):
    if path.endswith('.glb'):
        data = open(path, 'rb').read()
        jlen = struct.unpack_from('<I', data, 12)[0]
        doc = json.loads(data[20:20 + jlen])
        blen = struct.unpack_from('<I', data, 20 + jlen)[0]
        buffers = [data[28 + jlen:28 + jlen + blen]]
    else:
        doc = json.load(open(path))
        buffers = []
        for b in doc['buffers']:
            uri = b['uri']
            if uri.startswith('data:'):
                buffers.append(base64.b64decode(uri.split(',', 1)[1]))
            else:
                buffers.append(open(os.path.join(os.path.dirname(path), uri), 'rb').read())
    return doc, buffers


def accessor(doc, buffers, index):
    a = doc['accessors'][index]
    assert 'sparse' not in a, 'sparse accessors are not read here'
    view = doc['bufferViews'][a['bufferView']]
    n = COMPONENTS[a['type']]
    size = SIZES[a['componentType']]
    stride = view.get('byteStride', n * size)
    base = view.get('byteOffset', 0) + a.get('byteOffset', 0)
    data = buffers[view['buffer']]
    out = []
    for i in range(a['count']):
        v = struct.unpack_from('<' + FORMATS[a['componentType']] * n, data, base + i * stride)
        out.append(tuple(float(x) for x in v))
    return out


def quat_matrix(q):
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def local_affine(node):
    """(3x3 linear part, translation) of a node's TRS (no matrix nodes in these assets)."""
    assert 'matrix' not in node
    r = quat_matrix(node.get('rotation', [0, 0, 0, 1]))
    s = node.get('scale', [1, 1, 1])
    t = node.get('translation', [0, 0, 0])
    return [[r[i][j] * s[j] for j in range(3)] for i in range(3)], list(t)


def compose(a, b):
    la, ta = a
    lb, tb = b
    l = [[sum(la[i][k] * lb[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    t = [sum(la[i][k] * tb[k] for k in range(3)) + ta[i] for i in range(3)]
    return l, t


def world_of(doc, node):
    parent = {c: p for p, n in enumerate(doc['nodes']) for c in n.get('children', [])}
    chain = []
    while node is not None:
        chain.append(node)
        node = parent.get(node)
    m = ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 0])
    for n in reversed(chain):
        m = compose(m, local_affine(doc['nodes'][n]))
    return m


def sample_weights(doc, buffers, anim, node, count, t):
    """LINEAR weights of `node` in animation `anim` at clip time t (looped as ohref's default)."""
    a = doc['animations'][anim]
    for ch in a['channels']:
        if ch['target']['node'] != node or ch['target']['path'] != 'weights':
            continue
        s = a['samplers'][ch['sampler']]
        assert s.get('interpolation', 'LINEAR') == 'LINEAR'
        keys = [k[0] for k in accessor(doc, buffers, s['input'])]
        vals = [v[0] for v in accessor(doc, buffers, s['output'])]
        duration = max(keys[-1] for keys in [keys])
        t = math.fmod(t, duration)
        if t <= keys[0]:
            return vals[:count]
        if t >= keys[-1]:
            return vals[-count:]
        k = max(i for i in range(len(keys)) if keys[i] <= t)
        u = (t - keys[k]) / (keys[k + 1] - keys[k])
        return [vals[k * count + i] * (1 - u) + vals[(k + 1) * count + i] * u for i in range(count)]
    return None


def posed(doc, buffers, node, weights, prim_index, vertices):
    mesh = doc['meshes'][doc['nodes'][node]['mesh']]
    prim = mesh['primitives'][prim_index]
    pos = accessor(doc, buffers, prim['attributes']['POSITION'])
    deltas = [accessor(doc, buffers, t['POSITION']) for t in prim.get('targets', [])]
    l, t = world_of(doc, node)
    out = []
    for v in vertices:
        p = list(pos[v])
        for w, d in zip(weights, deltas):
            p = [p[i] + w * d[v][i] for i in range(3)]
        out.append([sum(l[i][k] * p[k] for k in range(3)) + t[i] for i in range(3)])
    return out


def most_moved(doc, buffers, node, prim_index, weights, n):
    """The n vertices of distinct bind positions that the weights move furthest (ties: lowest index)."""
    prim = doc['meshes'][doc['nodes'][node]['mesh']]['primitives'][prim_index]
    bind = accessor(doc, buffers, prim['attributes']['POSITION'])
    deltas = [accessor(doc, buffers, t['POSITION']) for t in prim.get('targets', [])]
    def moved(v):
        return sum(abs(sum(w * d[v][i] for w, d in zip(weights, deltas))) for i in range(3))
    chosen, seen = [], set()
    for v in sorted(range(len(bind)), key=lambda v: (-moved(v), v)):
        if bind[v] not in seen:
            seen.add(bind[v])
            chosen.append(v)
        if len(chosen) == n:
            break
    return chosen


def cpp(x):
    """A C++ float literal of x to 9 significant digits."""
    text = '%.9g' % x
    return text + ('' if '.' in text or 'e' in text else '.0') + 'f'


def main(assets):
    cases = [
        # (asset, node, primitive, weights: 'rest' | (animation, time) | explicit list)
        ('morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf', 0, 0, 'rest'),
        ('morph_conformance/SimpleMorph/glTF/SimpleMorph.gltf', 0, 0, (0, 1.5)),
        ('morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf', 0, 0, (0, 1.0)),
        ('morph_conformance/AnimatedMorphCube/glTF/AnimatedMorphCube.gltf', 0, 0, (0, 2.9)),
        ('morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf', 1, 0, 'rest'),
        ('morph_conformance/MorphPrimitivesTest/glTF/MorphPrimitivesTest.gltf', 1, 1, 'rest'),
        ('morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf', 0, 1, (1, 1.3)),
        ('morph_conformance/MorphStressTest/glTF/MorphStressTest.gltf', 0, 1, (2, 0.7)),
        # RobotExpressive's face in the rest pose with a job's {"Angry": 1} (its Head node has no skin).
        ('RobotExpressive/RobotExpressive.glb', 13, 0, [1.0, 0.0, 0.0]),
        ('RobotExpressive/RobotExpressive.glb', 13, 2, [0.0, 0.25, 0.5]),
    ]
    print('// asset, node, primitive, clip (-1: the rest pose), clip time, job morphWeights, bind position, posed position')
    for path, node, prim, how in cases:
        doc, buffers = load(os.path.join(assets, path))
        mesh = doc['meshes'][doc['nodes'][node]['mesh']]
        count = len(mesh['primitives'][0].get('targets', []))
        job = ''
        if isinstance(how, list):  # a job's morphWeights by the targets' names
            weights = how
            clip, time = -1, 0.0
            job = ' '.join('%s=%g' % (n, w) for n, w in zip(mesh['extras']['targetNames'], how))
        elif how == 'rest':
            weights = doc['nodes'][node].get('weights', mesh.get('weights', [0.0] * count))
            clip, time = -1, 0.0
        else:
            clip, time = how
            weights = sample_weights(doc, buffers, clip, node, count, time)
        vertices = most_moved(doc, buffers, node, prim, weights, 3)
        bind = accessor(doc, buffers, mesh['primitives'][prim]['attributes']['POSITION'])
        print('    // weights %s' % ', '.join('%.6g' % w for w in weights))
        for v, p in zip(vertices, posed(doc, buffers, node, weights, prim, vertices)):
            print('    {"%s", %d, %d, %d, %s, "%s", {%s}, {%s}},' %
                  (path, node, prim, clip, cpp(time), job, ', '.join(map(cpp, bind[v])), ', '.join(map(cpp, p))))


if __name__ == '__main__':
    main(sys.argv[1] if len(sys.argv) > 1 else '../shared/assets')
