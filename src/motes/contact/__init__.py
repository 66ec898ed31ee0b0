"""Contact with colliders: planes, boxes, spheres and meshes, with restitution and friction."""
