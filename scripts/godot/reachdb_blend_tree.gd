# Builds Godot 3 AnimationTree blend spaces from a reachdb export's
# manifest.json (docs/export.md, "Blend spaces"), so nobody transcribes the
# coordinates by hand.
#
#   godot3 --no-window --path PROJECT -s res://reachdb_blend_tree.gd -- \
#       res://clips/manifest.json res://reach_blend.tscn
#
# PROJECT holds the exported folder with the clips already imported (open
# it in the editor once: each clip's .import sidecar from `--preset godot`
# makes Godot bake at the clip's rate with the optimizer off). The saved
# scene holds the first clip's character, one AnimationPlayer with every
# clip's animation (named after the clip's file stem) and one AnimationTree
# per blend space, named after the space, the first one active. Its root is
# an AnimationNodeBlendSpace1D (one axis) or AnimationNodeBlendSpace2D (two
# axes: auto_triangles off and the manifest's triangles, two per grid cell,
# when the clips are on a grid); drive it with
# tree.set("parameters/blend_position", coordinate or Vector2). Three axes
# are not built: Godot 3 has no 3-D blend space (export two axes).
extends SceneTree


func _init():
	var args = Array(OS.get_cmdline_args())
	var at = args.find("--")
	if at < 0 or args.size() < at + 3:
		_fail("usage: godot3 --no-window -s reachdb_blend_tree.gd -- MANIFEST.json OUT.tscn")
		return
	var scene = build(args[at + 1])
	if scene == null:
		quit(2)
		return
	var packed = PackedScene.new()
	var err = packed.pack(scene)
	scene.free()
	if err == OK:
		err = ResourceSaver.save(args[at + 2], packed)
	if err != OK:
		_fail("cannot save %s: error %d" % [args[at + 2], err])
		return
	print("reachdb_blend_tree: wrote %s" % args[at + 2])
	quit(0)


func _fail(message):
	printerr("reachdb_blend_tree: " + message)
	quit(2)


# The scene (a Spatial) for the manifest at manifest_path, or null after
# printing why.
static func build(manifest_path):
	var file = File.new()
	if file.open(manifest_path, File.READ) != OK:
		printerr("reachdb_blend_tree: cannot read " + manifest_path)
		return null
	var parsed = JSON.parse(file.get_as_text())
	file.close()
	if parsed.error != OK or typeof(parsed.result) != TYPE_DICTIONARY:
		printerr("reachdb_blend_tree: %s is not JSON" % manifest_path)
		return null
	var manifest = parsed.result
	var blend = manifest.get("blend_space")
	if blend == null or blend["spaces"].empty():
		printerr("reachdb_blend_tree: %s has no blend space (export with --blend-space)" % manifest_path)
		return null
	if blend["axes"].size() > 2:
		printerr("reachdb_blend_tree: %d axes: Godot 3 blend spaces have one or two" % blend["axes"].size())
		return null
	var folder = manifest_path.get_base_dir()
	var root = Spatial.new()
	root.name = "ReachBlendSpaces"
	var player = AnimationPlayer.new()
	player.name = "AnimationPlayer"
	var character = null
	for clip in manifest["clips"]:
		var imported = load(folder.plus_file(clip["file"]))
		if imported == null:
			printerr("reachdb_blend_tree: cannot load %s: import the folder first" % clip["file"])
			return null
		var instance = imported.instance()
		var source = _find_player(instance)
		if source == null or source.get_animation_list().empty():
			printerr("reachdb_blend_tree: %s has no animation" % clip["file"])
			return null
		# A copy, so the saved scene holds the animation rather than a
		# reference into the import cache.
		player.add_animation(_stem(clip["file"]), source.get_animation(source.get_animation_list()[0]).duplicate())
		if character == null:
			character = instance
			character.name = "Character"
			var animated = character.get_path_to(source.get_node(source.root_node))
			player.root_node = NodePath("../Character/" + str(animated))
		else:
			instance.free()
	root.add_child(character)
	character.owner = root
	root.add_child(player)
	player.owner = root
	var first = true
	for space in blend["spaces"]:
		var tree = AnimationTree.new()
		tree.name = space["name"].replace(".", "_").replace(" ", "__").replace("=", "_")
		tree.tree_root = _blend_space(space)
		root.add_child(tree)
		tree.owner = root
		tree.anim_player = tree.get_path_to(player)
		tree.active = first
		first = false
	return root


static func _blend_space(space):
	var axes = space["axes"]
	var node
	if axes.size() == 1:
		node = AnimationNodeBlendSpace1D.new()
		# max before min: each setter clamps against the other.
		node.max_space = axes[0]["max"]
		node.min_space = axes[0]["min"]
		if axes[0]["grid_divisions"] != null:
			node.snap = (axes[0]["max"] - axes[0]["min"]) / axes[0]["grid_divisions"]
		node.value_label = axes[0]["name"]
	else:
		node = AnimationNodeBlendSpace2D.new()
		node.auto_triangles = space["triangles"] == null
		node.max_space = Vector2(axes[0]["max"], axes[1]["max"])
		node.min_space = Vector2(axes[0]["min"], axes[1]["min"])
		if axes[0]["grid_divisions"] != null:
			node.snap = Vector2((axes[0]["max"] - axes[0]["min"]) / axes[0]["grid_divisions"],
					(axes[1]["max"] - axes[1]["min"]) / axes[1]["grid_divisions"])
		node.x_label = axes[0]["name"]
		node.y_label = axes[1]["name"]
	for i in range(space["clips"].size()):
		var animation = AnimationNodeAnimation.new()
		animation.animation = _stem(space["clips"][i])
		var c = space["coordinates"][i]
		node.add_blend_point(animation, c[0] if axes.size() == 1 else Vector2(c[0], c[1]))
	if axes.size() == 2 and space["triangles"] != null:
		for t in space["triangles"]:
			node.add_triangle(t[0], t[1], t[2])
	return node


static func _find_player(node):
	if node is AnimationPlayer:
		return node
	for child in node.get_children():
		var found = _find_player(child)
		if found != null:
			return found
	return null


static func _stem(file):
	return file.get_file().get_basename()
