"""The meshcat viewer: the swing scene, the static page and the live server."""
