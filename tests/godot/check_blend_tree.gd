# Checks the AnimationTree that scripts/godot/reachdb_blend_tree.gd built
# (tests/godot/godot_cases.py):
#   godot3 --no-window --path PROJECT -s res://check_blend_tree.gd -- MANIFEST.json SCENE.tscn OUT.json
# For the first blend space, at the first, middle and last frame: each clip
# at its own blend point against the clip played alone by the AnimationPlayer
# (every bone's world position, metres), and at the middle of every triangle
# edge the blend against its two clips (each bone's rotation on the arc
# between theirs, radians; its translation on the segment, metres).
extends SceneTree

const Util = preload("res://check_util.gd")

const kBlendToleranceRad = 1e-4  # Godot blends in 32-bit floats: ~1e-6 rad
const kBlendToleranceM = 1e-4


func _init():
	var args = Array(OS.get_cmdline_args())
	var at = args.find("--")
	var manifest = Util.read_json(args[at + 1])
	var space = manifest["blend_space"]["spaces"][0]
	var scene = load(args[at + 2]).instance()
	get_root().add_child(scene)
	var player = scene.get_node("AnimationPlayer")
	var skeleton = Util.find(scene.get_node("Character"), "Skeleton")
	var tree = null
	for child in scene.get_children():
		if child is AnimationTree and child.active:
			tree = child
	# The tree's blend space behind a TimeSeek, to sample it at given times.
	var graph = AnimationNodeBlendTree.new()
	graph.add_node("space", tree.tree_root)
	graph.add_node("seek", AnimationNodeTimeSeek.new())
	graph.connect_node("seek", 0, "space")
	graph.connect_node("output", 0, "seek")
	tree.tree_root = graph
	tree.process_mode = AnimationTree.ANIMATION_PROCESS_MANUAL
	var clip = manifest["clips"][0]
	var last_s = (clip["frame_count"] - 1) / float(clip["fps"])
	var times = [0.0, round(clip["frame_count"] / 2) / float(clip["fps"]), last_s]
	var result = {"points": 0, "point_worst_m": 0.0, "point_worst_at": "", "blends": 0,
			"blend_worst_rad": 0.0, "blend_worst_m": 0.0, "blend_tolerance_rad": kBlendToleranceRad,
			"finite": true}
	var names = space["clips"]
	# Every clip alone first, then the tree: (re)activating an AnimationTree
	# makes its next pass blend a seek to 0 into the pose (Godot 3.2.3).
	var alone = {}
	tree.active = false
	for name in names:
		player.play(_stem(name))
		for t in times:
			player.seek(t, true)
			alone[[name, t]] = _pose(skeleton)
	player.stop()
	tree.active = true
	tree.advance(0)
	for i in range(names.size()):
		for t in times:
			var blended = _blended(tree, skeleton, space["coordinates"][i], t)
			var want = alone[[names[i], t]]
			for b in range(want["world"].size()):
				var d = want["world"][b].distance_to(blended["world"][b])
				if d > result["point_worst_m"]:
					result["point_worst_m"] = d
					result["point_worst_at"] = "%s at %.3f s of %s" % [skeleton.get_bone_name(b), t, names[i]]
		result["points"] += 1
	var edges = {}
	for tri in space["triangles"]:
		for k in range(3):
			var a = int(min(tri[k], tri[(k + 1) % 3]))
			var b = int(max(tri[k], tri[(k + 1) % 3]))
			edges[[a, b]] = true
	for edge in edges.keys():
		var ca = space["coordinates"][edge[0]]
		var cb = space["coordinates"][edge[1]]
		var middle = [(ca[0] + cb[0]) / 2.0, (ca[1] + cb[1]) / 2.0]
		for t in times:
			var a = alone[[names[edge[0]], t]]
			var b = alone[[names[edge[1]], t]]
			var m = _blended(tree, skeleton, middle, t)
			for k in range(m["local"].size()):
				var qa = a["local"][k].basis.get_rotation_quat()
				var qb = b["local"][k].basis.get_rotation_quat()
				var qm = m["local"][k].basis.get_rotation_quat()
				var off_arc = _angle(qm, qa) + _angle(qm, qb) - _angle(qa, qb)
				result["blend_worst_rad"] = max(result["blend_worst_rad"], off_arc)
				var oa = a["local"][k].origin
				var ob = b["local"][k].origin
				var om = m["local"][k].origin
				var off_segment = om.distance_to(oa) + om.distance_to(ob) - oa.distance_to(ob)
				result["blend_worst_m"] = max(result["blend_worst_m"], off_segment)
				var w = m["world"][k]
				for x in [w.x, w.y, w.z]:
					if is_nan(x) or is_inf(x):
						result["finite"] = false
		result["blends"] += 1
	print("check: %d points, worst %.6f mm (%s)" % [result["points"], result["point_worst_m"] * 1e3, result["point_worst_at"]])
	print("check: %d edge middles, worst %.7f rad off the arc, %.7f m off the segment" % [result["blends"], result["blend_worst_rad"], result["blend_worst_m"]])
	if result["blend_worst_m"] > kBlendToleranceM or not result["finite"]:
		result["blend_worst_rad"] = INF
	Util.write_json(args[at + 3], result)
	quit(0)


# The tree at coordinates (1 or 2) at t s.
func _blended(tree, skeleton, coordinates, t):
	tree.set("parameters/space/blend_position", coordinates[0] if coordinates.size() == 1 else Vector2(coordinates[0], coordinates[1]))
	tree.set("parameters/seek/seek_position", t)
	tree.advance(0)
	return _pose(skeleton)


# {"world": world position of each bone, "local": each bone's pose relative to its rest}.
func _pose(skeleton):
	var world = []
	var local = []
	for i in range(skeleton.get_bone_count()):
		world.append((skeleton.global_transform * skeleton.get_bone_global_pose(i)).origin)
		local.append(skeleton.get_bone_pose(i))
	return {"world": world, "local": local}


# The angle between two rotations, radians; atan2 of the chord rather than
# acos of the dot, which loses ~1e-3 rad near 0 in 32-bit floats.
static func _angle(a, b):
	if a.dot(b) < 0:
		b = -b
	return 4.0 * atan2((a - b).length(), (a + b).length())


static func _stem(file):
	return file.get_file().get_basename()

